# Type hints for the ganglion package (the extension ganglion._ganglion and its wrappers); docs/python.md.
from os import PathLike
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from ganglion import hexapod as hexapod
from ganglion.builder import CircuitBuilder as CircuitBuilder

__version__: str

class ConfigError(ValueError):
    """A circuit, profile, checkpoint or value was refused; the message is the loader's
    "FILE:LINE:COL: field 'PATH': what was expected"."""

class UsageError(ValueError):
    """A hexapod flag was refused; the message names the flag."""

class DeviceFault(RuntimeError):
    """A body failed at run time."""

_Path = str | PathLike[str]

class Network:
    @staticmethod
    def load(path: _Path, overrides: Sequence[tuple[str, str]] = ..., seed: int | None = ...,
             plugins: Sequence[_Path] = ..., threads: int | None = ..., plastic: bool = ...) -> Network: ...
    @staticmethod
    def from_dict(description: Mapping[str, Any], name: str = ..., seed: int | None = ...,
                  plugins: Sequence[_Path] = ..., threads: int | None = ..., plastic: bool = ...) -> Network: ...
    @staticmethod
    def cuba(seed: int = ..., core_size: int = ..., scale: float = ..., threads: int | None = ...) -> Network:
        """The CUBA benchmark network of ganglion-cuba, without recorders (same seed: same network)."""
    @property
    def tick(self) -> int:
        """The next tick to run."""
    @property
    def threads(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def groups(self) -> list[dict[str, Any]]:
        """One dict per group: name, model, size, first (its first global neuron id)."""
    @property
    def projections(self) -> list[str]: ...
    @property
    def modulators(self) -> list[str]: ...
    def run(self, ticks: int, progress: Callable[[int, int], None] | None = ...,
            progress_every: int = ...) -> int:
        """Runs `ticks` ticks with the GIL released and returns the ticks run. progress(done, ticks) every
        progress_every ticks, with the GIL. Ctrl-C raises KeyboardInterrupt at a tick boundary."""
    def finish(self) -> None:
        """Applies the learning step the last tick left pending (run() does it before its next tick)."""
    def spikes(self, group: str) -> npt.NDArray[np.int64]:
        """The group's spike recorder: (n, 2) int64, columns tick and group-local neuron."""
    def last_spikes(self) -> npt.NDArray[np.uint32]:
        """spikes(t) of the last tick run, global neuron ids."""
    def probe(self, group: str, field: str) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]:
        """A state recorder's samples: ticks, and values of shape (samples, neurons)."""
    def weight_snapshots(self, connection: str) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float32]]:
        """A weight recorder's snapshots: ticks, and weights of shape (snapshots, synapses) by synapse id."""
    def state(self, group: str, field: str) -> npt.NDArray[Any]:
        """The group's state field now, a read-only view (no copy) that changes as the network runs."""
    def weights(self, projection: str) -> npt.NDArray[np.float32]:
        """Weights by synapse id (after the pending learning step)."""
    def synapses(self, projection: str) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32]]:
        """Group-local pre and post index of each synapse id."""
    def set_weights(self, projection: str, weights: npt.ArrayLike) -> None: ...
    def set_modulator(self, name: str, value: float) -> None: ...
    def modulator(self, name: str) -> float: ...
    def inject(self, group: str, neuron: int, value: float, receptor: int = ...) -> None:
        """Input into a neuron, arriving at the next tick."""
    def energy(self, profiles: Sequence[str] | None = ...) -> dict[str, Any]:
        """ganglion-run's energy.json without its metrics, as a dict: counts, one entry per profile (default: the
        circuit's), numerical_warnings."""
    def save_checkpoint(self, path: _Path) -> None: ...
    def load_checkpoint(self, path: _Path) -> None: ...
    def write_outputs(self, dir: _Path) -> list[str]:
        """Writes the recorders' files as ganglion-run does; returns their names."""
    def on_io(self, callback: Callable[[int, npt.NDArray[np.uint32]], bool | None] | None) -> None:
        """callback(tick, spikes) in every tick's io phase (global ids); returning True stops the run."""

def energy_profiles() -> list[str]:
    """The names of the shipped energy profiles."""

def load(path: _Path, *, overrides: Mapping[str, Any] | None = ..., seed: int | None = ...,
         plugins: Sequence[_Path] = ..., threads: int | None = ..., plastic: bool = ...) -> Network: ...
def load_nir(path: _Path, *, dt: float, name: str | None = ..., record: Iterable[str] = ..., reset: str = ...,
             current: str = ..., integration: str = ..., max_delay: int | None = ..., seed: int | None = ...,
             threads: int | None = ...) -> Network: ...
def build(description: Mapping[str, Any], *, name: str = ..., seed: int | None = ...,
          plugins: Sequence[_Path] = ..., threads: int | None = ..., plastic: bool = ...) -> Network: ...
