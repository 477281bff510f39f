"""``python -m mcwcm``: the same as the ``mcwcm`` command."""

from .cli import main_entry

main_entry()
