"""What the commands share: the format option, writing output files without losing what the user
wrote, progress on a terminal, and the axes and ASCII options."""

from __future__ import annotations

import filecmp
import json
import os
import re
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import click

from ..algebra.terms import ascii_text
from ..errors import DexgroupError, did_you_mean


class Choice(click.Choice):
    """click's Choice, whatever the case (`JSON`), and with a suggestion for a misspelt value."""

    def __init__(self, choices):
        super().__init__(choices, case_sensitive=False)

    def convert(self, value, param, ctx):
        try:
            return super().convert(value, param, ctx)
        except click.BadParameter:
            self.fail(f"{value!r} is not one of {', '.join(map(repr, self.choices))}"
                      f"{did_you_mean(str(value).lower(), self.choices)}", param, ctx)


FORMATS = Choice(["text", "json"])


DISAGREES = 1  # the exit code of a claim, rule or derivation that the certificate does not confirm


def _emit(fmt: str, text: str, data: dict) -> None:
    if fmt == "json":
        click.echo(json.dumps(data, indent=2, ensure_ascii=False))
    else:
        click.echo(text)


FORCE = click.option("--force", is_flag=True, help="Replace an existing output file that differs from what is written.")


def _output_target(path: str, wanted: str):
    """The Path of an output file, refused (bad-output) where it is a folder or its folder is missing."""
    target = Path(path)
    if target.is_dir():
        raise DexgroupError(f"{path} is a directory; give {wanted}", path=path, label="bad-output")
    if not target.parent.is_dir():
        raise DexgroupError(f"cannot write {path}: there is no directory {target.parent}", path=path,
                            label="bad-output")
    return target


def plot_target(plot: str | None) -> None:
    """Check a `--plot FILE` before the work it draws: an SVG, PNG or PDF, and matplotlib there."""
    if not plot:
        return
    from ..errors import require

    if not plot.lower().endswith((".svg", ".png", ".pdf")):
        raise DexgroupError(f"cannot plot as '{plot}': use .svg, .png or .pdf", path=plot, label="bad-output")
    require("matplotlib", "--plot", plot)


def _write_new(path: str, write, force: bool) -> None:
    """Write the output file `path` by `write(tmp)`, a path beside it with the same suffix, then move it
    into place. An existing file with other content is kept unless `force` (nothing the user wrote is
    lost); one with the same content is left as it is. A failure leaves no partial file."""
    target = _output_target(path, "a file name to write")
    fd, tmp = tempfile.mkstemp(prefix=".dexgroup-", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    try:
        write(tmp)
        if target.exists():
            if filecmp.cmp(tmp, target, shallow=False):
                return
            if not force:
                raise DexgroupError(f"{path} exists and differs from what would be written; it is not overwritten "
                                    "(give --force to replace it, or choose another name)", path=path, label="exists")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as a file opened for writing would be, not mkstemp's 0600
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _axes(actuate: str | None) -> list[str] | None:
    """The actuators of `--actuate A1,B1` (or `"A1 B1"`: an axis's name has no space in it), and a
    combined one whole, `(1 * A2 + 1 * A3)` (a stray bracket on its own: the parser says why)."""
    return re.findall(r"\([^()]*\)|[^,\s()]+|[()]", actuate) if actuate else None


def _plain(text: str, ascii: bool) -> str:
    """`--ascii`: the whole text in plain ASCII, its prose (…, ←, –) as well as its terms."""
    if not ascii:
        return text
    return ascii_text(text)


MODEL_SUFFIXES = (".urdf", ".xml", ".mjcf")


@contextmanager
def _progress(label: str, fmt: str):
    """A progress callback `(done, total)`: a bar on stderr when it is a terminal, else silent."""
    if not (sys.stderr.isatty() and fmt == "text"):
        yield lambda done, total: None
        return
    with click.progressbar(length=1, label=label, file=sys.stderr) as bar:
        shown = [0.0]

        def update(done, total):
            # Drawn at most ten times a second: a survey may report 10⁵ classes, and drawing
            # the bar for each costs more than the classes.
            now = time.monotonic()
            if now - shown[0] < 0.1 and done < total:
                return
            shown[0] = now
            bar.length = total
            bar.update(done - bar.pos)

        yield update


@contextmanager
def _stages(label: str):
    """A progress callback `(stage)`: the stage and the time so far on one line of stderr,
    when it is a terminal, cleared at the end; silent otherwise (pipes, files, tests)."""
    if not sys.stderr.isatty():
        yield lambda stage: None
        return
    start = time.monotonic()

    def show(stage: str) -> None:
        click.echo(f"\r\x1b[K{label}: {stage} ({time.monotonic() - start:.0f} s)", nl=False, err=True)

    try:
        yield show
    finally:
        click.echo("\r\x1b[K", nl=False, err=True)
