"""``python -m tenseg.cli``: the ``tenseg`` command."""

from . import main

if __name__ == "__main__":
    main()
