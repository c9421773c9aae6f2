"""`design`, `repair` and `sweep`: from a task to a hand (dexgroup.design), on one process or Dask."""

from __future__ import annotations

import re
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import click

from ..errors import DexgroupError, did_you_mean, unreadable
from .common import FORCE, Choice, _emit, _plain, _write_new, plot_target

FORMATS3 = Choice(["text", "json", "markdown"])
WORKERS = click.option("--workers", type=click.IntRange(min=1), default=1, show_default=True,
                       help="Worker processes: 1 runs here; N starts a local Dask cluster of N processes.")
BAR = 24  # the progress bar's width
SCHEDULER = click.option("--scheduler", metavar="tcp://HOST:8786", help="Run on this running Dask cluster instead.")


class _Range(click.ParamType):
    """`3` or `2..4`."""

    name = "N|A..B"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        m = re.fullmatch(r"\s*(\d+)\s*(?:\.\.\s*(\d+)\s*)?", str(value))
        if not m:
            self.fail(f"{value!r} is neither a number nor a range A..B", param, ctx)
        lo, hi = int(m[1]), int(m[2] or m[1])
        if not 1 <= lo <= hi:
            self.fail(f"{value!r}: the fingers go from 1 up, A ≤ B", param, ctx)
        return lo, hi


def _kinds(text: str) -> tuple[str, ...]:
    from ..design.space import KINDS

    kinds = tuple(k.strip().upper() for k in text.split(",") if k.strip())
    bad = [k for k in kinds if k not in KINDS]
    if bad or not kinds:
        raise click.BadParameter(f"{', '.join(bad) or text!r}: the joints are {', '.join(KINDS)} "
                                 "(revolute, prismatic, helical, cylindrical, universal, spherical)",
                                 param_hint="--joints")
    return tuple(dict.fromkeys(kinds))


def _contacts(text: str | None) -> tuple[str, ...] | None:
    if not text:
        return None
    from ..hand.catalog import contact_names, load_contacts

    names = contact_names(load_contacts())
    out = []
    for name in (x.strip() for x in text.split(",") if x.strip()):
        if name not in names:
            raise click.BadParameter(f"unknown contact type {name!r}{did_you_mean(name, list(names))}",
                                     param_hint="--contacts")
        out.append(names[name].name)
    return tuple(dict.fromkeys(out))


@contextmanager
def _reporter(label: str, fmt: str):
    """A progress callback `(stage, done, total)`: one line on stderr when it is a terminal."""
    if not (sys.stderr.isatty() and fmt == "text"):
        yield lambda stage, done, total: None
        return
    start, shown = time.monotonic(), [0.0]

    def show(stage, done, total):
        now = time.monotonic()
        if now - shown[0] < 0.1 and (total is None or done < total):
            return
        shown[0] = now
        of = f"/{total:,}" if total else ""
        bar = f"[{'#' * (BAR * done // total):<{BAR}}] " if total else ""
        click.echo(f"\r\x1b[K{label}: {bar}{stage} {done:,}{of} ({now - start:.0f} s)", nl=False, err=True)

    try:
        yield show
    finally:
        click.echo("\r\x1b[K", nl=False, err=True)


def executor(workers: int, scheduler: str | None):
    from ..design.cluster import executor as make

    return make(workers, scheduler)


def _output_dir(path: str) -> Path:
    target = Path(path)
    if target.exists() and not target.is_dir():
        raise DexgroupError(f"{path} is a file; -o takes a directory to write the designs into", path=path,
                            label="bad-output")
    if not target.parent.is_dir():
        raise DexgroupError(f"cannot write into {path}: there is no directory {target.parent}", path=path,
                            label="bad-output")
    return target


@click.command()
@click.option("--target", required=True, metavar="SET",
              help="The object's displacement set to design for, e.g. 'G(z)'.")
@click.option("--fingers", type=_Range(), default="3", show_default=True, help="How many fingers: N, or A..B.")
@click.option("--max-joints", type=click.IntRange(min=0, max=4), default=2, show_default=True,
              help="Joints per finger, at most.")
@click.option("--joints", "kinds", default="R,P,H,C,U,S", show_default=True, help="The joint kinds to use.")
@click.option("--contacts", help="The contact types to use, comma-separated (default: the whole catalog).")
@click.option("--max-actuators", type=click.IntRange(min=0), help="Leave out designs that need more actuators.")
@click.option("--limit", type=click.IntRange(min=0), default=10, show_default=True,
              help="How many designs to list (each certified); 0: every design.")
@click.option("--uncontrollable", is_flag=True, help="Also list designs that no choice of actuators controls.")
@WORKERS
@SCHEDULER
@click.option("-o", "out", type=click.Path(),
              help="Write each design into this directory as a .hand with its derivation.")
@click.option("--format", "fmt", type=FORMATS3, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
@FORCE
def design(target, fingers, max_joints, kinds, contacts, max_actuators, limit, uncontrollable, workers, scheduler,
           out, fmt, ascii, force) -> None:
    """Hand architectures whose object can make exactly the displacements SET, cheapest first: fewest joints,
    then actuators, then the simplest contacts, then a control proved before one certified; each one's
    derivation proves SET and its certificate agrees."""
    from ..design.search import Problem, design as search
    from ..design.space import Vocabulary
    from ..present import design as rep, printers

    if out:
        _output_dir(out)
    voc = Vocabulary(kinds=_kinds(kinds), contacts=_contacts(contacts), max_joints=max_joints)
    problem = Problem(target, fingers, voc, max_actuators, limit, uncontrollable)
    describe = (printers.text if not ascii else _ascii_text) if out else None
    with executor(workers, scheduler) as ex, _reporter("design", fmt) as progress:
        result = search(problem, ex, progress, describe)
    if out:
        folder = Path(out)
        folder.mkdir(exist_ok=True)
        for n, d in enumerate(result.designs, 1):
            path = folder / f"{n:02d}-design-{d.hash}.hand"
            text = rep.hand_file(d)
            _write_new(str(path), lambda tmp, text=text: Path(tmp).write_text(text, encoding="utf-8"), force)
        click.echo(f"wrote {len(result.designs)} design{'s' * (len(result.designs) != 1)} into {out}", err=True)
    _show(fmt, ascii, result, rep.design_markdown, rep.design_text, rep.design_json, "designs above are those certified")


@click.command()
@click.argument("file", type=click.Path())
@click.option("--target", metavar="SET", help="Repair the object's set to SET instead of what the actuators leave.")
@click.option("--max-edits", type=click.IntRange(min=1, max=3), default=2, show_default=True,
              help="Try up to this many edits together.")
@click.option("--limit", type=click.IntRange(min=0), default=10, show_default=True,
              help="How many repairs to list (each verified); 0: every one.")
@WORKERS
@SCHEDULER
@click.option("--format", "fmt", type=FORMATS3, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
def repair(file, target, max_edits, limit, workers, scheduler, fmt, ascii) -> None:
    """The smallest edits of FILE after which its actuate lines leave nothing uncontrolled (or its set is SET):
    a contact's type, a joint added, removed or retyped, a relation added or dropped, an actuator added or moved;
    fewest edits first, each verified by its analysis and certificate."""
    from .. import api
    from ..design.repair import repair as search
    from ..present import design as rep

    hand = api.load(file)
    with executor(workers, scheduler) as ex, _reporter("repair", fmt) as progress:
        result = search(hand, target, max_edits, limit, ex, progress)
    _show(fmt, ascii, result, rep.repair_markdown, rep.repair_text, rep.repair_json, "repairs above are those verified")


@click.command()
@click.argument("spec", type=click.Path())
@click.option("--db", type=click.Path(), help="The SQLite table of results (default: SPEC with .sqlite); a rerun "
              "skips what it holds.")
@click.option("--contact", "contacts", multiple=True, metavar="TYPE",
              help="A folder's models: every tip's contact type (repeatable, each a member; default "
                   "point-with-friction).")
@click.option("--posture", "postures", multiple=True, metavar="reference|random[:SEED]|keyframe:NAME|JOINT=VALUE,…",
              help="A folder's models: the posture of their geometry (repeatable, each a member; default reference).")
@click.option("--palm", help="A folder's models: the palm body (default: where the tips' chains meet).")
@click.option("--tip", "tips", multiple=True, metavar="BODY[@x,y,z]",
              help="A folder's models: a fingertip body, and the contact point in its frame (repeatable).")
@click.option("--tol", metavar="DEG,METRES", help="A folder's models: the relations' tolerance (default 0.5,0.0005).")
@WORKERS
@SCHEDULER
@click.option("--plot", type=click.Path(), metavar="FILE",
              help="Draw the summary (object sets, fewest actuators per slot value) as SVG, PNG or PDF.")
@click.option("--format", "fmt", type=FORMATS3, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
@FORCE
def sweep(spec, db, contacts, postures, palm, tips, tol, workers, scheduler, plot, fmt, ascii, force) -> None:
    """Every member of the family SPEC analysed: its set, status, certificate and fewest actuators, in a
    table keyed by each member's canonical hash; a rerun skips what is done, Ctrl-C keeps every finished
    result. SPEC is a .hand template with slots {name: A | B} and a repeat block over the fingers, or a
    folder of URDF and MJCF models, each imported with the options given and analysed at each posture."""
    from ..design.sweep import sweep as run
    from ..present import design as rep

    plot_target(plot)  # before the sweep
    path = Path(spec)
    if not spec:  # not Path(""), the current folder
        raise unreadable(spec)
    family = _models(spec, contacts, postures, palm, tips, tol) if path.is_dir() else \
        _template(spec, contacts, postures, palm, tips, tol)
    table = Path(db) if db else path.with_suffix(".sqlite")
    with executor(workers, scheduler) as ex, _reporter("sweep", fmt) as progress:
        result = run(family, table, ex, progress)
    if plot:
        _write_new(plot, lambda tmp: rep.sweep_plot(result, tmp), force)
        click.echo(f"wrote {plot}", err=True)
    _show(fmt, ascii, result, rep.sweep_markdown, rep.sweep_text, rep.sweep_json, "results above are those finished")


def _template(spec, *model_options):
    from ..design.family import parse_family

    try:
        text = Path(spec).read_text(encoding="utf-8")
    except OSError as err:
        raise unreadable(spec, err) from None  # before any option's refusal: the file is what is wrong
    given = [o for o, v in zip(("--contact", "--posture", "--palm", "--tip", "--tol"), model_options) if v]
    if given:
        raise click.BadParameter(f"{', '.join(given)} read a folder of models; {spec} is a template",
                                 param_hint=given[0])
    return parse_family(text, spec)


def _models(spec, contacts, postures, palm, tips, tol):
    from ..design.models import model_family
    from .models import _model_options

    options = _model_options(palm, tips, "point-with-friction", (), tol)
    return model_family(spec, contacts or ("point-with-friction",), postures or ("reference",), options)


def _show(fmt: str, ascii: bool, result, markdown, text, as_json, which: str) -> None:
    """Print a result in its format; exit 130 where it was interrupted (what it holds is kept)."""
    if fmt == "markdown":
        click.echo(_plain(markdown(result), ascii))
    else:
        _emit(fmt, _plain(text(result), ascii), as_json(result))
    if not result.complete:
        click.echo(f"interrupted: the {which} so far", err=True)
        sys.exit(130)


def _ascii_text(a) -> str:
    from ..present import printers

    return printers.text(a, ascii=True)

