"""`contacts`: each contact type of the catalog, its equivalent derived from the Bruyninckx–Hunt chain."""

from __future__ import annotations

import click

from ..hand.catalog import load_contacts
from ..present import contacts as printed
from .common import FORMATS, _emit


@click.command()
@click.argument("name", required=False)
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
def contacts(name: str | None, fmt: str, ascii: bool) -> None:
    """Each contact type of the catalog (or NAME): its equivalent derived from the Bruyninckx–Hunt chain."""
    from ..certificate.contacts import contact  # numpy: not for `check`

    names = [name] if name else list(load_contacts())
    found = [contact(n) for n in names]  # a catalog entry the chain contradicts is an error (exit 2)
    _emit(fmt, "\n\n".join(printed.text(d, ascii) for d in found),
          {"contacts": [printed.to_json(d, ascii) for d in found]})
