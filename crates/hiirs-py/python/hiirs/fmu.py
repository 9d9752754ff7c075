"""The nonlinear HIIRS as FMI 2.0 co-simulation FMUs (as ``hiirs fmu``), for any FMI
importer (FMPy, Simulink, Dymola/OpenModelica, …): ``hiirs-struts`` (the hydraulics, both
struts moved by the host; inputs ``compression_left/right``, ``compression_velocity_left/right``,
``load_resistance``) and ``hiirs-halfcar`` (the roll-plane car of :func:`hiirs.simulate` on the
host's road; inputs ``road_left/right``, ``road_velocity_left/right``,
``lateral_acceleration``). Their parameters are
the config keys (:func:`hiirs.config_keys`), starting at the values of ``config``.

The FMU's binary is the shared library of the ``hiirs-fmu`` crate (``libhiirs_fmu.so``,
linux64), built by ``cargo build --release -p hiirs-fmu`` (and by the workspace build): name it
with ``binary=`` or the environment variable ``HIIRS_FMU_BINARY``.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional

from . import _hiirs

__all__ = ["MODELS", "export"]

#: The two FMUs, by short name.
MODELS = {"struts": "hiirs-struts", "halfcar": "hiirs-halfcar"}

#: The environment variable naming the FMU binary.
BINARY_VARIABLE = "HIIRS_FMU_BINARY"


def _binary(binary: Optional[os.PathLike]) -> str:
    if binary is not None:
        return os.fspath(binary)
    named = os.environ.get(BINARY_VARIABLE)
    if named:
        return named
    raise FileNotFoundError(
        "the FMU binary libhiirs_fmu.so: give binary= or set HIIRS_FMU_BINARY (build it with "
        "`cargo build --release -p hiirs-fmu`; it is target/release/libhiirs_fmu.so)"
    )


def export(
    path: os.PathLike,
    config: Any = None,
    model: Optional[str] = None,
    binary: Optional[os.PathLike] = None,
    design: Optional[Mapping[str, Any]] = None,
) -> Dict[str, str]:
    """Writes FMUs whose start values are ``config`` (None: the defaults; a dict of dotted
    keys; or the path of a TOML file) with ``design`` (dotted keys) on top.

    With ``model`` ("struts", "halfcar", or their full names) ``path`` is the ``.fmu`` file
    written; without it ``path`` is a folder (created if needed) that receives both
    ``hiirs-struts.fmu`` and ``hiirs-halfcar.fmu``. Returns ``{model name: file}``.

    Bad input (a key, a value, a path that cannot be written) raises :class:`ValueError`; a
    missing binary :class:`FileNotFoundError`; a failure while writing :class:`OSError`.
    """
    lib = _binary(binary)
    extra = dict(design) if design is not None else None
    if model is not None:
        name = MODELS.get(model, model)
        if name not in MODELS.values():
            raise ValueError(f"model {model!r}: expected 'struts' or 'halfcar'")
        target = os.fspath(path)
        _hiirs.fmu_export(target, name, lib, config, extra)
        return {name: target}
    folder = os.fspath(path)
    os.makedirs(folder, exist_ok=True)
    written = {}
    for name in MODELS.values():
        target = os.path.join(folder, name + ".fmu")
        _hiirs.fmu_export(target, name, lib, config, extra)
        written[name] = target
    return written
