"""Files of the study and of its users.

- :mod:`nongauss.io.study_files`: the study's HDF5 files (maps, per-map statistics,
  the kurtosis and products tables, spectrum, cluster model, scalars, frames);
- :mod:`nongauss.io.user_maps`: the maps users bring (``.npy``, FITS, HDF5) and the
  tables and maps the command line writes;
- :mod:`nongauss.atomic`: files that appear only once complete.
"""

from nongauss.atomic import CorruptFileError, atomic_h5, atomic_path
from nongauss.io.study_files import *  # noqa: F403 - the study's readers and writers
from nongauss.io.study_files import __all__ as _study_files
from nongauss.io.user_maps import (
    InputError,
    check_user_map,
    read_user_map,
    write_user_map,
    write_user_table,
)

__all__ = [
    "CorruptFileError",
    "InputError",
    "atomic_h5",
    "atomic_path",
    "check_user_map",
    "read_user_map",
    "write_user_map",
    "write_user_table",
    *_study_files,
]
