"""The ``[gripper] model`` key of problem files: a built-in model of the same gripper, or a URDF file of it.

Checked when a problem is loaded (:func:`check_model_key`), so that a key naming a missing file, a file that
is not URDF, or the model of another gripper is refused (exit 2) instead of being ignored by planners that
do not read the model. The check reads the URDF as XML (no Pinocchio): the root must be ``<robot>``; a
``fluid-gripper`` model needs two ``*_contact`` links and no suction cups, a ``stu-hand`` model needs
suction-cup links (``*_cup_*``), the naming of :mod:`graspopt.kinematics.urdf`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from graspopt.errors import InvalidInput

if TYPE_CHECKING:  # the XML parser is imported only to read a URDF path (start-up: built-in names need none)
    import xml.etree.ElementTree as ET

__all__ = ["check_model_key", "MAX_URDF_BYTES"]

#: the largest URDF read (the built-in STU hand is ~60 kB)
MAX_URDF_BYTES = 20_000_000
_BUILTIN = ("fluid-gripper", "stu-hand")


def _kind_of_urdf(root: ET.Element) -> str | None:
    links = [str(e.get("name", "")) for e in root.iter("link")]
    if any("_cup_" in n for n in links):
        return "stu-hand"
    if sum(n.endswith("_contact") for n in links) >= 2:
        return "fluid-gripper"
    return None


def check_model_key(gripper: Any, file: str | None = None) -> None:
    """InvalidInput unless ``gripper.model`` is the gripper's own built-in name or a URDF file of that gripper."""
    kind = getattr(gripper, "kind", None)
    model = getattr(gripper, "model", None)
    if kind not in _BUILTIN or not isinstance(model, str):
        return
    head = f"{file}: " if file else ""
    where = f"{head}[gripper] model = {model!r}"
    expected = f"{kind!r} or a path to a URDF file of a {kind}"

    def bad(why: str) -> InvalidInput:
        return InvalidInput(
            f"{where}: {why}; expected {expected}", file=file, key="model", value=model, expected=expected
        )

    if model in _BUILTIN:
        if model != kind:
            raise bad(f"the built-in model of another gripper (this [gripper] is kind = {kind!r})")
        return
    path = Path(model)
    try:
        if not path.exists():
            raise bad("no such file")
        if not path.is_file():
            raise bad("not a file")
        if path.stat().st_size > MAX_URDF_BYTES:
            raise bad(f"{path.stat().st_size} bytes, more than a URDF of {MAX_URDF_BYTES // 1_000_000} MB")
        raw = path.read_bytes()
    except OSError as e:
        raise bad(f"cannot read ({e.strerror or e})") from None
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise bad("not a URDF (not UTF-8 text)") from None
    except (ET.ParseError, RecursionError, ValueError) as e:
        raise bad(f"not a URDF (XML: {' '.join(str(e).split())[:80]})") from None
    if root.tag != "robot":
        raise bad(f"not a URDF (root element <{root.tag}>, expected <robot>)")
    got = _kind_of_urdf(root)
    if got != kind:
        what = f"the model of a {got}" if got else "a URDF without the fingertip contact links of a fluid gripper"
        if got is None and kind == "stu-hand":
            what = "a URDF without suction-cup links (*_cup_*)"
        raise bad(what)
