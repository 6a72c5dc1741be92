"""Where the real datasets are: the ``shared`` folder beside the project, or ``ACTIVITYKG_SHARED``.

Tests, benchmarks and notebooks read the real recordings in place through these functions; the
data are never copied into the project.
"""

from __future__ import annotations

import os
from pathlib import Path

from grounding.errors import ActivityKGError

ENV = "ACTIVITYKG_SHARED"

#: Paths of the datasets inside the shared folder.
KIT_TAKES = Path("data/kit_bimacs_zed/zed_data/zed_derived_data/subject_2/task_1_k_cooking")
KIT = Path("data/kit_bimacs_zed")
CAD120_EVAR = Path("data/cad120/evar_annotations")
CAD120_QSR = Path("data/cad120/qsr_detector")
NTU = Path("data/ntu_rgbd")
QCSP = Path("data/qcsp")
OWL_TIME = Path("data/owl-time/time")
SOMA = Path("ontologies/soma")


class SharedDataMissing(ActivityKGError):
    """The shared data folder (or a dataset in it) is not where it was looked for."""


def shared_folder() -> Path:
    """The shared folder: ``$ACTIVITYKG_SHARED`` if set, else ``../shared`` from the project or working dir."""
    if os.environ.get(ENV):
        folder = Path(os.environ[ENV]).expanduser()
        if not folder.is_dir():
            raise SharedDataMissing(f"{ENV}={folder} is not a folder")
        return folder
    project = Path(__file__).resolve().parent.parent
    for candidate in (project.parent / "shared", Path.cwd().parent / "shared", Path.cwd() / "shared"):
        if (candidate / "data").is_dir():
            return candidate
    raise SharedDataMissing(f"no shared data folder found: set {ENV} or place it at {project.parent / 'shared'}")


def dataset(relative: Path | str) -> Path:
    """A dataset path inside the shared folder, e.g. ``dataset(KIT_TAKES)``."""
    path = shared_folder() / relative
    if not path.exists():
        raise SharedDataMissing(f"{path} does not exist (expected inside the shared folder)")
    return path
