"""Results store: the HDF5 file of a run (see docs/results.md for its layout)."""

from ressort.store.hdf5 import (
    ResultsReader,
    ResultsStore,
    StoredConcept,
    StreamWriter,
    open_results,
)

__all__ = ["ResultsReader", "ResultsStore", "StoredConcept", "StreamWriter", "open_results"]
