"""Placeholder: being written."""

import click


@click.command("view")
def view_command() -> None:
    """(being written)"""
