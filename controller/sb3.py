"""A torch-free reader of stable-baselines3 (SB3) checkpoints: the policy MLP as numpy arrays.

An SB3 save is a zip holding ``data`` (JSON: spaces, hyper-parameters) and ``policy.pth``, the
policy's ``state_dict`` in PyTorch's zip serialisation: ``<archive>/data.pkl`` (a pickled
``OrderedDict`` of tensors) and ``<archive>/data/<key>`` (each tensor storage as raw
little-endian numbers). Each tensor in ``data.pkl`` is the call
``torch._utils._rebuild_tensor_v2(storage, offset, size, stride, requires_grad, hooks)``, its
storage a persistent id ``("storage", torch.FloatStorage, key, location, numel)``.

:func:`load_policy` reads it with the standard library (``zipfile``, ``pickle``) and
numpy: a restricted ``pickle.Unpickler`` resolves exactly three globals (the
``OrderedDict``, the tensor rebuild and the float storage types) to local stand-ins that build
numpy arrays from the ``data/<key>`` entries, and refuses any other class, so a checkpoint
can never run code. Values become float64. PyTorch (hundreds of MB) is not needed for a
13k-parameter network.

The layout read is SB3's actor MLP: Linear layers ``<extractor>.policy_net.{0, 2, 4, ...}``
(the odd indices are the activations, tanh by SB3's default) and ``action_net``, the mean of
the Gaussian policy; the deterministic action is that mean. Every reading error is one
:class:`CheckpointError` line naming the file.
"""

from __future__ import annotations

import collections
import io
import json
import pickle
import re
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

POLICY_ENTRY = "policy.pth"
"""The policy's ``state_dict`` inside an SB3 zip."""
EXTRACTORS = ("policy_extractor", "mlp_extractor")
"""Prefixes of the actor MLP: the CIRCLES split actor-critic policy's, and SB3's own."""
ACTION_NET = "action_net"
"""The last Linear layer: the Gaussian policy's mean."""

#: Storage types of PyTorch's legacy typed storages and their dtype on disk (little-endian).
_STORAGE_DTYPES = {"FloatStorage": np.dtype("<f4"), "DoubleStorage": np.dtype("<f8")}


class CheckpointError(ValueError):
    """A checkpoint that cannot be read as an SB3 MLP policy; the message is one line."""


@dataclass(frozen=True)
class _Storage:
    """A storage type named in ``data.pkl`` (``torch.FloatStorage``), as a dtype."""

    dtype: np.dtype


def _rebuild_tensor(
    storage: np.ndarray, offset: int, size: tuple, stride: tuple, *_: Any
) -> np.ndarray:
    """``torch._utils._rebuild_tensor_v2``'s tensor as a float64 array (a copy)."""
    item = storage.itemsize
    view = np.lib.stride_tricks.as_strided(
        storage[offset:], shape=tuple(size), strides=tuple(s * item for s in stride)
    )
    return np.array(view, dtype=np.float64)


class _TensorUnpickler(pickle.Unpickler):
    """Unpickles a ``state_dict``: tensors become numpy arrays, every other class is refused.

    Args:
        file: the ``data.pkl`` stream.
        records: the ``data/<key>`` entries, ``key -> bytes``.
        where: the checkpoint as errors name it.
    """

    _GLOBALS = {
        ("collections", "OrderedDict"): collections.OrderedDict,
        ("torch._utils", "_rebuild_tensor_v2"): _rebuild_tensor,
        **{("torch", name): _Storage(dtype) for name, dtype in _STORAGE_DTYPES.items()},
    }

    def __init__(self, file: io.BytesIO, records: dict[str, bytes], where: str) -> None:
        super().__init__(file)
        self.records = records
        self.where = where

    def find_class(self, module: str, name: str) -> Any:
        """The stand-in of an allowed global; any other is a :class:`CheckpointError`."""
        found = self._GLOBALS.get((module, name))
        if found is None:
            raise CheckpointError(f"{self.where}: {POLICY_ENTRY} refers to {module}.{name}")
        return found

    def persistent_load(self, pid: Any) -> np.ndarray:
        """The storage ``("storage", type, key, location, numel)`` as a 1-D array."""
        if not (isinstance(pid, tuple) and len(pid) == 5 and pid[0] == "storage"):
            raise CheckpointError(f"{self.where}: {POLICY_ENTRY} has a storage id {pid!r}")
        kind, key, numel = pid[1], str(pid[2]), pid[4]
        if not isinstance(kind, _Storage) or key not in self.records:
            raise CheckpointError(f"{self.where}: {POLICY_ENTRY} lacks the storage {key}")
        data = np.frombuffer(self.records[key], dtype=kind.dtype)
        if data.size != numel:
            raise CheckpointError(
                f"{self.where}: {POLICY_ENTRY} storage {key} has {data.size} values"
                f" (expected {numel})"
            )
        return data


def read_state_dict(path: str | Path) -> dict[str, np.ndarray]:
    """Every tensor of the checkpoint's ``policy.pth``, by name, as float64 arrays.

    Raises:
        CheckpointError: one line naming ``path``: no such file, not a zip, no
            ``policy.pth``, or a ``policy.pth`` that is not a plain tensor ``state_dict``.
    """
    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise CheckpointError(f"{where}: no such checkpoint file")
    try:
        with zipfile.ZipFile(path) as outer:
            if POLICY_ENTRY not in outer.namelist():
                raise CheckpointError(f"{where}: not an SB3 checkpoint (no {POLICY_ENTRY})")
            inner_bytes = outer.read(POLICY_ENTRY)
        with zipfile.ZipFile(io.BytesIO(inner_bytes)) as inner:
            names = inner.namelist()
            pkl = [n for n in names if re.fullmatch(r"[^/]+/data\.pkl", n)]
            if len(pkl) != 1:
                raise CheckpointError(f"{where}: {POLICY_ENTRY} has no <archive>/data.pkl")
            folder = pkl[0].removesuffix("data.pkl") + "data/"
            records = {n.removeprefix(folder): inner.read(n) for n in names if n.startswith(folder)}
            raw = inner.read(pkl[0])
    except zipfile.BadZipFile:
        raise CheckpointError(f"{where}: not a zip file (an SB3 checkpoint is one)") from None
    try:
        state = _TensorUnpickler(io.BytesIO(raw), records, where).load()
    except CheckpointError:
        raise
    except Exception as exc:  # a malformed pickle of any kind becomes one line
        raise CheckpointError(f"{where}: {POLICY_ENTRY} does not unpickle ({exc})") from None
    if not isinstance(state, dict) or not all(
        isinstance(k, str) and isinstance(v, np.ndarray) for k, v in state.items()
    ):
        raise CheckpointError(f"{where}: {POLICY_ENTRY} is not a state_dict of tensors")
    return dict(state)


def read_policy_kwargs(path: str | Path) -> dict[str, Any]:
    """``policy_kwargs`` of the checkpoint's ``data`` JSON (``{}`` when absent or unreadable)."""
    try:
        with zipfile.ZipFile(path) as z:
            data = json.loads(z.read("data"))
    except (KeyError, ValueError, OSError, zipfile.BadZipFile):
        return {}
    kwargs = data.get("policy_kwargs") if isinstance(data, dict) else None
    return kwargs if isinstance(kwargs, dict) else {}


@dataclass(frozen=True)
class MLPPolicy:
    """The deterministic actor of an SB3 MLP policy: tanh hidden layers, then the action mean.

    Attributes:
        weights: the Linear layers' weights, ``(out, in)`` each; the last is ``action_net``'s.
        biases: their biases, ``(out,)`` each.
        source: the checkpoint file it was read from.
    """

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    source: str = ""

    @property
    def n_inputs(self) -> int:
        """Size of the observation the policy takes."""
        return int(self.weights[0].shape[1])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """The action means, shape ``(n, n_out)``, for observations of shape ``(n, n_inputs)``."""
        h = np.asarray(obs, dtype=np.float64)
        for w, b in zip(self.weights[:-1], self.biases[:-1], strict=True):
            h = np.tanh(h @ w.T + b)
        return h @ self.weights[-1].T + self.biases[-1]


def _layer(state: dict[str, np.ndarray], name: str, n_in: int, where: str) -> tuple:
    """``(weight, bias)`` of the Linear layer ``name`` taking ``n_in`` inputs (checked)."""
    w, b = state.get(f"{name}.weight"), state.get(f"{name}.bias")
    if w is None or b is None:
        raise CheckpointError(f"{where}: unexpected layer layout (no {name}.weight/.bias)")
    if w.ndim != 2 or w.shape[1] != n_in or b.shape != (w.shape[0],):
        raise CheckpointError(
            f"{where}: unexpected layer layout ({name}.weight {w.shape}, {name}.bias {b.shape};"
            f" expected (n, {n_in}) and (n,))"
        )
    return w, b


def policy_from_state(
    state: dict[str, np.ndarray], where: str, n_inputs: int | None = None, n_hidden: int = 4
) -> MLPPolicy:
    """The actor MLP of a ``state_dict``: ``policy_net.{0, 2, ...}`` then ``action_net``.

    Args:
        state: the tensors by name (:func:`read_state_dict`).
        where: the checkpoint as errors name it.
        n_inputs: the observation size the caller feeds (None: any).
        n_hidden: the number of hidden Linear layers expected.

    Raises:
        CheckpointError: one line naming ``where``, for a missing layer, a layer of an
            unexpected shape or number, or another input size.
    """
    prefix = next((p for p in EXTRACTORS if f"{p}.policy_net.0.weight" in state), None)
    if prefix is None:
        raise CheckpointError(
            f"{where}: unexpected layer layout (no {' or '.join(EXTRACTORS)}.policy_net.0)"
        )
    hidden = sorted(
        int(m[1]) for k in state if (m := re.fullmatch(rf"{prefix}\.policy_net\.(\d+)\.weight", k))
    )
    expected = list(range(0, 2 * n_hidden, 2))
    if hidden != expected:
        raise CheckpointError(
            f"{where}: unexpected layer layout ({prefix}.policy_net layers {hidden}; expected"
            f" {expected})"
        )
    first = state[f"{prefix}.policy_net.0.weight"]
    width = int(first.shape[1]) if first.ndim == 2 else -1
    if n_inputs is not None and width != n_inputs:
        raise CheckpointError(f"{where}: the policy takes {width} inputs (expected {n_inputs})")
    layers = []
    for i in expected:
        layers.append(_layer(state, f"{prefix}.policy_net.{i}", width, where))
        width = int(layers[-1][0].shape[0])
    layers.append(_layer(state, ACTION_NET, width, where))
    if layers[-1][0].shape[0] != 1:
        raise CheckpointError(
            f"{where}: unexpected layer layout ({ACTION_NET} has {layers[-1][0].shape[0]}"
            " outputs; expected 1)"
        )
    return MLPPolicy(tuple(w for w, _ in layers), tuple(b for _, b in layers), where)


def load_policy(path: str | Path, n_inputs: int | None = None, n_hidden: int = 4) -> MLPPolicy:
    """The deterministic actor of the SB3 checkpoint ``path`` (see the module doc).

    Raises:
        CheckpointError: one line naming ``path`` (see :func:`read_state_dict`,
            :func:`policy_from_state`), also for an activation other than SB3's default tanh.
    """
    where = str(path)
    state = read_state_dict(path)
    activation = read_policy_kwargs(path).get("activation_fn")
    if activation is not None and "Tanh" not in json.dumps(activation):
        raise CheckpointError(f"{where}: activation {activation!r} (only tanh is supported)")
    return policy_from_state(state, where, n_inputs, n_hidden)
