"""Placeholder: being written."""

from typing import Any


def structure_html(structure: Any) -> str:
    return repr(structure)


def structure_png(structure: Any) -> bytes | None:
    return None


def result_html(result: Any) -> str:
    return repr(result)
