"""Placeholder: being written."""

import click


@click.command("export")
def export_command() -> None:
    """(being written)"""
