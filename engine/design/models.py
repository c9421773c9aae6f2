"""A folder of URDF and MJCF models as a family for `dexgroup sweep`.

Each model file of the folder (`.urdf`, `.xml`, `.mjcf`; not its subfolders) is imported with
the same options (`models.importer.Options`: palm, tips, tolerance), once per contact type and
per posture given: those are the family's slots (`model`, `contact`, `posture`), as a
template's are, so the sweep's summary gives the object's sets and fewest actuators per model,
per contact and per posture. A member is the imported `.hand` text, whose `coordinates` block
holds the model's geometry at the posture: the analysis evaluates the certificate there too,
and the member's key (`hands.canonical_hash`) includes that geometry, so that one model at two
postures is two rows. A model that does not import is a member that is not a hand, with the
importer's message, as an invalid template member is.

The models are imported here, in the process that runs the sweep (the importer reads files and
may need MuJoCo); the workers receive the `.hand` texts.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from itertools import product
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import DexgroupError

if TYPE_CHECKING:
    from ..models.importer import Options  # numpy: imported by the sweep only when a model is

SUFFIXES = (".urdf", ".xml", ".mjcf")


@dataclass(frozen=True)
class ModelFamily:
    path: str  # the folder
    slots: dict[str, tuple[str, ...]]  # model (file names), contact, posture
    options: Options | None = None  # the import's other options (palm, tips, tolerance)

    def members(self) -> Iterator[tuple[dict[str, str], str | DexgroupError]]:
        """Every member: (its slot values, its .hand text, or the DexgroupError its import raised)."""
        names = list(self.slots)
        for choice in product(*(self.slots[n] for n in names)):
            values = dict(zip(names, choice))
            yield values, self._import(values)

    def __len__(self) -> int:
        n = 1
        for alts in self.slots.values():
            n *= len(alts)
        return n

    def _import(self, values: dict[str, str]) -> str | DexgroupError:
        from ..models.importer import Options, import_model

        opts = replace(self.options or Options(), contact=values["contact"], posture=values["posture"])
        try:
            return import_model(str(Path(self.path) / values["model"]), opts).text
        except DexgroupError as err:
            return err


def model_family(folder: str, contacts=("point-with-friction",), postures=("reference",),
                 options: Options | None = None) -> ModelFamily:
    """The family of the models in `folder` (see the module's docstring)."""
    root = Path(folder)
    files = tuple(sorted(p.name for p in root.iterdir() if p.is_file() and p.suffix.lower() in SUFFIXES))
    if not files:
        raise DexgroupError(f"{folder} holds no URDF or MJCF model (.urdf, .xml, .mjcf)", path=folder,
                            label="no-models")
    slots = {"model": files, "contact": tuple(dict.fromkeys(contacts)) or ("point-with-friction",),
             "posture": tuple(dict.fromkeys(postures)) or ("reference",)}
    return ModelFamily(str(root), slots, options)
