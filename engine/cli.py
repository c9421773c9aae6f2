"""The `dexgroup` command: a thin layer over the Python API.

Every command takes `--format`; JSON keys are documented in the README and
kept stable. Exit codes: 0 when everything agrees, 1 when a claim or a rule
fails or the certificate contradicts the derivation, 2 for bad input (one
located message per error on stderr, no traceback), 130 when interrupted.
"""

from __future__ import annotations

import json
import math
import sys
from contextlib import contextmanager

import click

from . import api
from .errors import DexgroupError, unreadable


class Choice(click.Choice):
    """click's Choice, whatever the case (`JSON`), and with a suggestion for a misspelt value."""

    def __init__(self, choices):
        super().__init__(choices, case_sensitive=False)

    def convert(self, value, param, ctx):
        try:
            return super().convert(value, param, ctx)
        except click.BadParameter:
            from .errors import did_you_mean

            self.fail(f"{value!r} is not one of {', '.join(map(repr, self.choices))}"
                      f"{did_you_mean(str(value).lower(), self.choices)}", param, ctx)


FORMATS = Choice(["text", "json"])
DISAGREES = 1  # the exit code of a claim, rule or derivation that the certificate does not confirm
API_ARGUMENTS = ("<claim>", "<actuate>", "<at>", "<tip>", "<palm>", "<contact>")  # where an API error stands, given as an option here


def _emit(fmt: str, text: str, data: dict) -> None:
    if fmt == "json":
        click.echo(json.dumps(data, indent=2, ensure_ascii=False))
    else:
        click.echo(text)


FORCE = click.option("--force", is_flag=True, help="Replace an existing output file that differs from what is written.")


def _output_target(path: str, wanted: str):
    """The Path of an output file, refused (bad-output) where it is a folder or its folder is missing."""
    from pathlib import Path

    target = Path(path)
    if target.is_dir():
        raise DexgroupError(f"{path} is a directory; give {wanted}", path=path, label="bad-output")
    if not target.parent.is_dir():
        raise DexgroupError(f"cannot write {path}: there is no directory {target.parent}", path=path,
                            label="bad-output")
    return target


def _write_new(path: str, write, force: bool) -> None:
    """Write the output file `path` by `write(tmp)`, a path beside it with the same suffix, then move it
    into place. An existing file with other content is kept unless `force` (nothing the user wrote is
    lost); one with the same content is left as it is. A failure leaves no partial file."""
    import filecmp
    import os
    import tempfile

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


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="dexgroup")
def cli() -> None:
    """What a multi-fingered hand can do with an object held in its fingertips."""


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def check(file: str, fmt: str) -> None:
    """Parse and validate FILE; one line per finger, and the structural mobility."""
    hand = api.load(file)
    # Only the format asked for: on a 1 MB file each costs a fifth of a second or more.
    click.echo(json.dumps(api.summary_json(hand), indent=2, ensure_ascii=False) if fmt == "json"
               else api.summary_text(hand))


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=Choice(["dot", "json", "text"]), default=None,
              help="What to print (default dot; text with --stages); with -o, what to write when OUT is not .svg/.png/.pdf.")
@click.option("--stages", is_flag=True, help="The graph as written, after serial reduction and after each parallel reduction.")
@click.option("--ascii", is_flag=True, help="Plain ASCII notation in the text output.")
@click.option("-o", "--output", type=click.Path(), help="Write to OUT; .svg, .png or .pdf are drawn by Graphviz's dot.")
@FORCE
def graph(file: str, fmt: str | None, stages: bool, ascii: bool, output: str | None, force: bool) -> None:
    """The graph of kinematic constraints of FILE (step 3), or with --stages its reductions (step 4)."""
    from pathlib import Path

    from .derivation.engine import derive
    from .derivation.graph import constraint_graph
    from .derivation.stages import stages as reductions
    from .present import graph as gr, stages as st

    hand = api.load(file)
    if stages:
        staged = reductions(hand, derive(hand))
        dot, data, text = st.to_dot(hand, staged), st.to_json(hand, staged, ascii), st.text(hand, staged, ascii)
    else:
        g = constraint_graph(hand)
        dot, data, text = gr.to_dot(g), gr.to_json(g), _plain(gr.text(g), ascii)
    if output and fmt is None:  # the file's suffix says what to write
        suffix = Path(output).suffix.lower().lstrip(".")
        if suffix in st.RENDER_FORMATS:
            _write_new(output, lambda tmp: st.render(dot, tmp), force)
            return
        fmt = {"dot": "dot", "gv": "dot", "json": "json", "txt": "text"}.get(suffix)
        if fmt is None:
            raise DexgroupError(f"cannot tell what to write to '{output}' from its suffix: use .svg, .png, .pdf "
                                f"(drawn by Graphviz), .dot, .json or .txt, or give --format", path=output,
                                label="bad-output")
    fmt = fmt or ("text" if stages else "dot")
    out = dot if fmt == "dot" else json.dumps(data, indent=2, ensure_ascii=ascii) + "\n" if fmt == "json" else text + "\n"
    if output:
        _write_new(output, lambda tmp: Path(tmp).write_text(out, encoding="utf-8"), force)
    else:
        click.echo(out, nl=False)


def _axes(actuate: str | None) -> list[str] | None:
    """The axes of `--actuate A1,B1` (or `"A1 B1"`: an axis's name has no space in it)."""
    import re

    return [a for a in re.split(r"[,\s]+", actuate) if a] if actuate else None


def _plain(text: str, ascii: bool) -> str:
    """`--ascii`: the whole text in plain ASCII, its prose (…, ←, –) as well as its terms."""
    if not ascii:
        return text
    from .algebra.terms import ascii_text

    return ascii_text(text)


MODEL_SUFFIXES = (".urdf", ".xml", ".mjcf")


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--actuate", help="Comma-separated axes the actuators hold, e.g. A1,B1,A2:z; draws what escapes them in red.")
@click.option("--at", "at", multiple=True, metavar="AXIS=VALUE",
              help="Draw the hand with this axis turned (radians) or slid by VALUE from the grasp, the rest of the "
                   "chain following (repeatable).")
@click.option("-o", "--output", required=True, type=click.Path(), help="OUT.svg, OUT.png or OUT.pdf.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True,
              help="What to print besides the file: a summary, or the drawing's data (coordinates of every element).")
@FORCE
def draw(file: str, actuate: str | None, at: tuple[str, ...], output: str, fmt: str, force: bool) -> None:
    """A 3-D drawing of FILE's hand at its witness geometry (a URDF or MJCF model: at its real
    geometry, imported with the defaults of `import`): links, joint axes, contacts with their
    normals, and the object's free motions as screw axes."""
    from pathlib import Path

    from .drawing import drawing
    from .render3d import FORMATS as DRAWN

    if Path(output).suffix.lstrip(".").lower() not in DRAWN:  # before any work
        raise DexgroupError(f"cannot draw as '{Path(output).suffix}': use .svg, .png or .pdf", path=output,
                            label="bad-output")
    geometry = where = None
    if Path(file).suffix.lower() in MODEL_SUFFIXES:  # a URDF or MJCF model: drawn at its real geometry
        from .importer import Options, import_model

        imp = import_model(file, Options())
        hand, geometry, where = imp.hand, imp.witness, f"real geometry of {file} at its grasp configuration"
    else:
        hand = api.load(file)
    values = {}
    for item in at:
        name, _, value = item.partition("=")
        try:
            values[name.strip()] = float(value)
        except ValueError:
            values[name.strip()] = float("nan")
        if not math.isfinite(values[name.strip()]):
            raise click.BadParameter(f"'{item}' is not AXIS=VALUE with a finite number VALUE", param_hint="--at")
    axes = _axes(actuate)
    d = drawing(hand, actuate=axes, at=values or None, geometry=geometry, where=where)
    _write_new(output, d.save, force)
    _emit(fmt, "\n".join([f"{output}: {d.title}", *d.notes]), d.to_json())


def model_options(command):
    """The options of how a URDF or MJCF model is read, as `import` takes them (and `report`)."""
    for option in reversed([
        click.option("--palm", help="The palm body (default: where the tips' chains meet)."),
        click.option("--tip", "tips", multiple=True, metavar="BODY[@x,y,z]",
                     help="A fingertip body, and the contact point in its frame (repeatable; default: the leaf"
                          " bodies)."),
        click.option("--contact", default="point-with-friction", show_default=True,
                     help="The contact type of every tip."),
        click.option("--at", "at", multiple=True, metavar="JOINT=VALUE",
                     help="Analyse this one configuration (radians, metres; repeatable); the relations that hold"
                          " there are kept."),
        click.option("--tol", metavar="DEG,METRES", help="Tolerance of the relations (default 0.5,0.0005)."),
    ]):
        command = option(command)
    return command


def _model_options(palm, tips, contact, at, tol):
    """The importer's Options from `model_options`."""
    from .importer import Options

    opts = Options(palm=palm, tips=[_tip(t) for t in tips], contact=contact)
    if at:
        opts.at = dict(_assignment(a) for a in at)
    if tol:
        try:
            opts.tol_deg, opts.tol_m = (float(x) for x in tol.split(","))
        except ValueError:
            raise click.BadParameter(f"'{tol}': write DEG,METRES, e.g. 0.5,0.0005", param_hint="--tol") from None
    return opts


@cli.command()
@click.argument("file", type=click.Path())
@click.option("-o", "--output", required=True, type=click.Path(), help="OUT.html: the page.")
@click.option("--actuate", help="Comma-separated axes the actuators hold, e.g. A1,B1; what escapes them in red.")
@model_options
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True,
              help="What to print besides the file: a line, or what the page holds.")
@FORCE
def report(file: str, output: str, actuate: str | None, palm, tips, contact, at, tol, fmt: str, force: bool) -> None:
    """One self-contained HTML page of FILE (a URDF or MJCF model at its real geometry, read as
    `import` reads it): an interactive 3-D view of the hand and the object's screws, with a
    slider per screw, the derivation, the staged graphs, the actuation schemes. The page
    fetches nothing."""
    from pathlib import Path

    if Path(output).suffix.lower() not in (".html", ".htm"):  # before any work
        raise DexgroupError(f"cannot write a report as '{Path(output).suffix}': use .html", path=output,
                            label="bad-output")
    model = Path(file).suffix.lower() in MODEL_SUFFIXES
    given = [o for o, v in (("--palm", palm), ("--tip", tips), ("--at", at), ("--tol", tol),
                            ("--contact", contact != "point-with-friction")) if v]
    if given and not model:
        raise click.BadParameter(f"{', '.join(given)} read a URDF or MJCF model; {file} is a .hand file",
                                 param_hint=given[0])
    source = file if model else api.load(file)
    page = api.report(source, actuate=_axes(actuate),
                      options=_model_options(palm, tips, contact, at, tol) if model else None)
    _write_new(output, page.save, force)
    a, size = page.analysis, len(page.html.encode("utf-8"))
    scene = page.scene
    _emit(fmt, f"wrote {output} ({size / 2**20:.1f} MB): hand \"{a.hand.name}\", {a.status}; "
               f"{len(scene['screws'])} screws, {sum(s['mode'] == 'finite' for s in scene['screws'])} along a finite"
               " branch",
          {"written": output, "bytes": size, "hand": a.hand.name, "status": a.status,
           "screws": [{"title": s["title"], "role": s["role"], "mode": s["mode"]} for s in scene["screws"]]})
    if not a.ok:
        sys.exit(DISAGREES)


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=Choice(["text", "markdown", "json", "latex"]), default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation (* for ·, & for ∩) for terminals without Unicode.")
@click.option("--actuate", help="Comma-separated axes to lock, e.g. A1,B1,A2:z; prints what escapes them.")
@click.option("--certify-steps", is_flag=True, help="Check every step numerically at the witness (slower).")
@click.option("--no-certificate", is_flag=True, help="Skip the numeric certificate of the result.")
@click.option("--rules", "rule_files", multiple=True, type=click.Path(),
              help="A rule file to use besides the shipped tables (repeatable); its rules are checked first.")
@click.option("--figures", is_flag=True, help="With --format latex: the staged graphs of kinematic constraints as TikZ.")
@click.option("--explain-rules", is_flag=True,
              help="After the derivation, how often each rule was tried, matched and failed a condition.")
@click.option("--suggest-rules", "suggest_file", type=click.Path(),
              help="Append the rules proposed for identified sets that pass the property check to this file "
                   "(never overwrites; a rule already there is not written again).")
def analyze(file: str, fmt: str, ascii: bool, actuate: str | None, certify_steps: bool, no_certificate: bool,
            rule_files: tuple[str, ...], figures: bool, explain_rules: bool, suggest_file: str | None) -> None:
    """Steps 1–4 of the analysis of FILE: the derivation of the object's displacement set."""
    from .analysis import analyze as run

    if figures and fmt != "latex":
        raise click.BadParameter("the figures are TikZ pictures in the LaTeX output: add --format latex",
                                 param_hint="--figures")
    hand = api.load(file)
    if suggest_file:
        _rule_file_to_append(suggest_file)  # before the analysis, which may take a while
    rules = None
    if rule_files:
        from .certificate.rulecheck import trusted_rules

        _rule_files_exist(rule_files)
        rules = trusted_rules(rule_files)  # a user's rule is property-checked before it is used
    axes = _axes(actuate)
    with _stages("analyze") as progress:
        a = run(hand, actuate=axes, certificate=not no_certificate, certify_steps=certify_steps, rules=rules,
                progress=progress)
    explained = None
    if explain_rules:
        from .rulebook.ruleset import RuleSet

        table = RuleSet.of(rules)
        mine = {r.id for r in table if rule_files and r.path in {str(f) for f in rule_files}}
        explained = a.derivation.explain_rules(table, always=mine)
    if fmt == "json":
        data = a.to_json(ascii)
        if explained is not None:
            data["explain_rules"] = explained
        click.echo(json.dumps(data, indent=2, ensure_ascii=ascii))
    elif fmt == "markdown":
        click.echo(a.markdown(), nl=False)
    elif fmt == "latex":
        click.echo(a.latex(figures=figures), nl=False)
    else:
        click.echo(a.text(ascii))
    if explained is not None and fmt != "json":
        click.echo(_explain_text(explained, len(RuleSet.of(rules))), err=fmt != "text")
    if suggest_file:
        from .learn import write_suggestions

        found = [s for s in [a.identification and a.identification.suggestion,
                             *(x.suggestion() for x in a.actuation)] if s is not None]
        written = write_suggestions(suggest_file, found)
        click.echo(f"{suggest_file}: " + (f"appended {', '.join(written)} (checked, not proved)" if written else
                                          "no new rule that holds to append"), err=True)
    if a.step_certificates and any(v != "holds" for v in a.step_certificates.values()):
        bad = [str(n) for n, v in a.step_certificates.items() if v != "holds"]
        click.echo(f"warning: steps {', '.join(bad)} are NOT certified by the numeric certificate", err=True)
    if not a.ok:
        for why in _contradictions(a):
            click.echo(f"error: the analysis is contradicted: {why}", err=True)
        sys.exit(DISAGREES)


def _contradictions(a) -> list[str]:
    """Why `a` is not ok: the derivation, then each `actuate` line that its certificate refutes."""
    out = []
    if a.status == "contradicted" or a.agrees is False:
        out.append(f"step ({a.contradicted_at}) fails its own certificate" if a.contradicted_at is not None else
                   f"the derived set fails the two-way membership check ({a.membership[1]})" if a.agrees else
                   f"the certificate finds dimension {a.certificate.finite_dim} near the grasp, the derivation {a.dim}")
    for x in a.actuation:
        if not x.ok:
            line = f"actuate {x.name + ': ' if x.name else ''}{' '.join(x.actuated)}"
            out.append(f"{line}: step ({x.contradicted_at}) of `analyze --actuate {','.join(x.actuated)}` fails its"
                       " own certificate" if x.contradicted_at is not None else
                       f"{line}: the certificate disagrees with the derived dimension {x.dim}")
    return out


def api_certify(hand):
    from .certificate.certify import certify

    return certify(hand)


def _explain_text(rows: list[dict], total: int) -> str:
    """`analyze --explain-rules`: one line per rule the derivation tried (and per user rule)."""
    out = ["", "rules tried (tried / matched / failed a condition), in table order:"]
    width = max((len(r["id"]) for r in rows), default=0)
    for r in rows:
        line = f"  {r['id']:<{width}}  {r['tried']:>5} / {r['matched']:>4} / {r['failed_condition']:>4}"
        line += "  used" if r["used"] else ""
        if r["failed_on"]:
            line += "  failed: " + ", ".join(f"{c} ×{n}" for c, n in r["failed_on"].items())
        if not r["tried"]:
            line += "  never tried: no word had a factor its pattern starts with"
        out.append(line + f"  ({r['file']}:{r['line']})")
    out.append(f"{total - sum(1 for r in rows if r['tried'])} other rules were never tried")
    return "\n".join(out)


def _rule_file_to_append(path: str) -> None:
    """`--suggest-rules FILE` appends to a rule file: refuse a folder that does not exist, and a file
    that does not read as rules (a .hand file given by mistake), before anything is written."""
    from .errors import Note
    from .rulebook.files import load_rules

    target = _output_target(path, "a rule file to append to")
    if target.exists():
        try:
            load_rules([target])
        except DexgroupError as err:
            err.notes.append(Note(f"--suggest-rules appends only to a rule file; nothing was written to {path}"))
            raise


def _rule_files_exist(files) -> None:
    from pathlib import Path

    for f in files:
        if not Path(f).is_file():
            err = unreadable(f)
            if err.label == "no-file":
                err.message = f"no such rule file: {f}"
            raise err


@cli.command("check-rules")
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def check_rules(files: tuple[str, ...], fmt: str) -> None:
    """Check every rule of FILES numerically: holds, fails, or cannot be checked.

    Exit code 0 when every rule holds, 1 otherwise, with a located message for each
    rule that does not (2 when a file cannot be read or parsed)."""
    from pathlib import Path

    from .certificate.rulecheck import check_rule, refusal
    from .rulebook.files import load_rules

    _rule_files_exist(files)
    rules = load_rules([Path(f) for f in files])
    checks = [check_rule(r) for r in rules]
    bad = [c for c in checks if not c.holds]
    if fmt == "json":
        click.echo(json.dumps({"rules": [c.to_json() for c in checks],
                               "errors": [refusal(c).to_json() for c in bad]}, indent=2, ensure_ascii=False))
    else:
        width = max((len(r.id) for r in rules), default=0)
        for c in checks:
            verdict = {"holds": "holds", "fails": "FAILS", "cannot-check": "CANNOT CHECK"}[c.verdict]
            click.echo(f"{c.rule.path}:{c.rule.line}: {c.rule.id:<{width}}  {verdict}: {c.evidence}"
                       f"  ({c.seconds:.2f} s)")
        counts = {v: sum(c.verdict == v for c in checks) for v in ("holds", "fails", "cannot-check")}
        click.echo(f"{len(checks)} rule{'s' if len(checks) != 1 else ''}: {counts['holds']} hold"
                   f"{'s' if counts['holds'] == 1 else ''}, {counts['fails']} fail{'s' if counts['fails'] == 1 else ''}, "
                   f"{counts['cannot-check']} cannot be checked")
        for c in bad:
            click.echo(refusal(c).render(), err=True)
    if bad:
        sys.exit(DISAGREES)


@contextmanager
def _progress(label: str, fmt: str):
    """A progress callback `(done, total)`: a bar on stderr when it is a terminal, else silent."""
    if not (sys.stderr.isatty() and fmt == "text"):
        yield lambda done, total: None
        return
    import time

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
    import time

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


class _Size(click.ParamType):
    name = "K|all"

    def convert(self, value, param, ctx):
        if isinstance(value, int) or value == "all":
            return value
        try:
            return int(value)
        except ValueError:
            self.fail(f"{value!r} is neither a number of axes nor 'all'", param, ctx)


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--size", type=_Size(),
              help="How many axes each scheme actuates (default: the structural mobility M); 'all': every K.")
@click.option("--minimal", is_flag=True, help="The least K for which some scheme controls the object, and those schemes.")
@click.option("--certify", is_flag=True,
              help="Settle each unreduced failing class by the local analysis of one of its schemes, and name what still escapes.")
@click.option("--list", "list_", is_flag=True, help="Stream every failing scheme as JSON Lines instead of the summary.")
@click.option("--limit", type=click.IntRange(min=0), default=None,
              help="How many classes to print (default 20); the rest are counted.")
@click.option("--plot", type=click.Path(), help="With --size all: draw the table, e.g. sizes.svg.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
@FORCE
def schemes(file: str, size, minimal: bool, certify: bool, list_: bool, limit: int | None, plot: str | None,
            fmt: str, ascii: bool, force: bool) -> None:
    """Step 5 for every actuation scheme of FILE: which control the object, and what escapes the others."""
    from . import schemes_report as rep
    from .schemes import actuable_axes, certify_failing, minimal as fewest, sizes, survey

    hand = api.load(file)
    m = api.mobility(hand)
    n_axes = len(actuable_axes(hand))  # a coupled follower is driven by its leaders' actuator
    if plot and size != "all":
        raise click.BadParameter("--plot draws the table of --size all", param_hint="--plot")
    if minimal and size is not None:
        raise click.BadParameter("--minimal finds the least K itself; leave out --size", param_hint="--size")
    for flag, given in (("--certify", certify), ("--list", list_)):
        if given and (minimal or size == "all"):
            raise click.BadParameter(f"{flag} goes with one size of scheme, not with "
                                     f"{'--minimal' if minimal else '--size all'}", param_hint=flag)
    if limit is not None and (list_ or size == "all"):
        raise click.BadParameter(f"--limit counts the classes printed, which {'--list' if list_ else '--size all'}"
                                 " does not print", param_hint="--limit")
    if plot and not plot.lower().endswith((".svg", ".png", ".pdf")):
        raise DexgroupError(f"cannot plot as '{plot}': use .svg, .png or .pdf", path=plot, label="bad-output")
    limit = rep.LIMIT if limit is None else limit

    def object_dim() -> int:
        """The derivation's, or with couplings (the derivation only bounds it) the certificate's."""
        from .analysis import derived_dim

        return derived_dim(hand) if not hand.couplings else api_certify(hand).finite_dim

    if minimal or size == "all":
        with _progress("schemes", fmt) as progress:
            if minimal:
                s = fewest(hand, progress=progress)
                done = s is None or s.complete
                obj = object_dim()
                _emit(fmt, _plain(rep.minimal_text(hand, s, m, obj, limit), ascii), rep.minimal_json(hand, s, m, obj))
            else:
                table = sizes(hand, progress=progress)
                done = table[-1].complete
                if plot:
                    _write_new(plot, lambda tmp: rep.sizes_plot(hand, table, tmp, m.M), force)
                    click.echo(f"wrote {plot}", err=True)
                _emit(fmt, _plain(rep.sizes_text(hand, table, m), ascii), rep.sizes_json(hand, table, m, object_dim()))
        if not done:
            click.echo("interrupted: the answer above covers the sizes surveyed so far", err=True)
            sys.exit(130)
        return
    k = m.M if size is None else size
    if size is None and k > n_axes:  # the user never asked for this K: say why it cannot be
        click.echo(_plain(f'hand "{hand.name}": {rep.too_few_axes(hand, k, n_axes)}', ascii))
        return
    if not 0 <= k <= n_axes:
        raise click.BadParameter(f"the hand has {n_axes} axes; --size must be between 0 and {n_axes}", param_hint="--size")
    with _progress("schemes", "json" if list_ else fmt) as progress:
        result = survey(hand, k, progress=progress)
    if certify and result.complete:
        with _progress("finite surveys", fmt) as progress:
            try:
                certify_failing(result, progress=progress)
            except KeyboardInterrupt:  # what is certified so far stays, the rest stays unreduced
                click.echo("interrupted: some unreduced classes were not surveyed", err=True)
    if list_:
        rep.stream_failing(result, sys.stdout.write, ascii)
    else:
        obj = object_dim()
        _emit(fmt, _plain(rep.schemes_text(hand, result, m, obj, ascii, limit), ascii),
              rep.schemes_json(hand, result, m, obj, ascii))
    if not result.complete:
        click.echo("interrupted: the summary above covers the schemes classified so far", err=True)
        sys.exit(130)


@cli.command()
@click.argument("file", type=click.Path())
@click.option("--claim", help='A displacement set to check, e.g. "{T(z)}·{R(C1, line(C1,C2))}".')
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="First of the three witness seeds.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def verify(file: str, claim: str | None, seed: int, fmt: str) -> None:
    """The numeric certificate of FILE: witness geometry, twist spaces, finite survey.

    With --claim, also whether the claimed displacement set is the object's: exit code 0
    when it is, 1 when it is not or the seeds cannot settle it.
    """
    from .report import verify_json, verify_text

    hand = api.load(file)
    seeds = (seed, seed + 1, seed + 2)
    with _stages("verify") as progress:
        result = api.verify(hand, claim, seeds, progress=progress)
    _emit(fmt, verify_text(hand, *result), verify_json(hand, *result))
    comparison = result[2]
    if comparison is not None and (comparison.verdict != "holds" or comparison.unstable):
        sys.exit(DISAGREES)


@cli.command("import")
@click.argument("file", type=click.Path())
@model_options
@click.option("-o", "out", type=click.Path(),
              help="Write the .hand file here (never over a different file without --force).")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@FORCE
def import_(file: str, palm, tips, contact, at, tol, out, fmt, force) -> None:
    """A URDF or MJCF model FILE as a .hand file: fingers, architectural relations, couplings."""
    from pathlib import Path

    from .importer import import_model

    imp = import_model(file, _model_options(palm, tips, contact, at, tol))
    for w in imp.warnings:
        click.echo(f"warning: {w}", err=True)
    if out:
        _write_new(out, lambda tmp: Path(tmp).write_text(imp.text, encoding="utf-8"), force)
    if fmt == "json":
        click.echo(json.dumps({**imp.report, "hand": imp.text, **({"written": out} if out else {})}, indent=2,
                              ensure_ascii=False))
    elif not out:
        click.echo(imp.text, nl=False)
    else:
        click.echo(f"wrote {out}: {len(imp.hand.fingers)} fingers, {len(imp.report['relations'])} relations,"
                   f" {len(imp.report['couplings'])} couplings")


def _tip(text: str):
    import numpy as np

    body, _, at = text.partition("@")
    if not at:
        return body, None
    try:
        xyz = np.array([float(v) for v in at.split(",")])
    except ValueError:
        xyz = np.zeros(0)
    if xyz.size != 3:
        raise click.BadParameter(f"'{text}': write BODY@x,y,z with three numbers", param_hint="--tip")
    return body, xyz


def _assignment(text: str):
    name, _, value = text.partition("=")
    try:
        return name, float(value)
    except ValueError:
        raise click.BadParameter(f"'{text}': write JOINT=VALUE, e.g. joint_1=0.3", param_hint="--at") from None


@cli.command()
@click.argument("name", required=False)
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
def contacts(name: str | None, fmt: str, ascii: bool) -> None:
    """Each contact type of the catalog (or NAME): its equivalent derived from the Bruyninckx–Hunt chain."""
    from .certificate.contacts import contact
    from .hand.catalog import load_contacts
    from .present import contacts as printed

    names = [name] if name else list(load_contacts())
    found = [contact(n) for n in names]  # a catalog entry the chain contradicts is an error (exit 2)
    _emit(fmt, "\n\n".join(printed.text(d, ascii) for d in found),
          {"contacts": [printed.to_json(d, ascii) for d in found]})


@cli.command()
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def catalog(fmt: str) -> None:
    """The catalog's hands: each name, which any command takes in place of a FILE."""
    rows = []
    for name, path in api.catalog().items():
        hand = api.load(path)
        rows.append({"name": name, "file": str(path), "fingers": len(hand.fingers), "axes": len(hand.axes()),
                     "M": api.mobility(hand).M, "description": _leading_comment(path)})
    width = max(len(r["name"]) for r in rows)
    text = "\n".join(f"{r['name']:<{width}}  {r['fingers']} fingers, {r['axes']:>2} axes, M = {r['M']:<2}  {r['description']}"
                     for r in rows)
    _emit(fmt, text, {"hands": rows})


def _leading_comment(path, width: int = 64) -> str:
    """A file's opening comment, shortened at a word to `width` characters."""
    import textwrap

    words = []
    for line in path.read_text(encoding="utf-8").split("\n"):
        if not line.startswith("#"):
            break
        words.append(line.lstrip("#").strip())
    return textwrap.shorten(" ".join(words), width, placeholder=" …")


def main(argv: list[str] | None = None) -> None:
    args = list(argv if argv is not None else sys.argv[1:])
    # Errors come out as JSON too when the user asked for JSON output.
    fmt_json = any(a.lower() == "--format=json" or (a == "--format" and b.lower() == "json")
                   for a, b in zip(args, args[1:] + [""]))
    try:
        cli.main(args=argv, prog_name="dexgroup", standalone_mode=False)
    except DexgroupError as err:
        if err.path in API_ARGUMENTS:  # the API names its argument; here it is an option
            err.path = "--" + err.path[1:-1]
        click.echo(err.render(), err=True)
        if fmt_json:
            click.echo(json.dumps(err.to_json(), indent=2, ensure_ascii=False))
        sys.exit(2)
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        sys.exit(130)
    except click.ClickException as err:
        err.show()
        if fmt_json and err.exit_code == 2:  # a bad option or argument: as JSON too, where JSON was asked for
            hint = None
            if isinstance(err, click.BadParameter):
                hint = err.param_hint if isinstance(err.param_hint, str) else (
                    err.param.get_error_hint(err.ctx) if err.param else None)
            click.echo(json.dumps(DexgroupError(err.format_message(), path=(hint or "<command line>").strip("'"),
                                                label="usage").to_json(), indent=2, ensure_ascii=False))
        sys.exit(err.exit_code)


if __name__ == "__main__":
    main()
