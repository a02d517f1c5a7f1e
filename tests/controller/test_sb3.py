"""The torch-free SB3 checkpoint reader on planted zips (built here with the standard library).

The zips mimic what ``torch.save`` writes into an SB3 save: ``policy.pth`` is a zip with
``archive/data.pkl`` (tensors pickled as ``torch._utils._rebuild_tensor_v2`` calls on persistent
``("storage", torch.FloatStorage, key, "cpu", numel)`` ids) and ``archive/data/<key>`` (raw
float32). Stand-in ``torch`` modules exist only while a zip is written, so that :mod:`pickle`
names the same globals PyTorch does; PyTorch itself is not needed.
"""

from __future__ import annotations

import collections
import io
import json
import os
import pickle
import sys
import types
import zipfile
from pathlib import Path

import numpy as np
import pytest

from i24sim.controller.sb3 import CheckpointError, load_policy, read_state_dict

# ---- writing SB3-like zips --------------------------------------------------------------------


class _Ref:
    """A storage to write: its key and values."""

    def __init__(self, key: str, values: np.ndarray) -> None:
        self.key, self.values = key, values


class _Tensor:
    """A tensor to pickle as ``_rebuild_tensor_v2(storage, offset, size, stride, ...)``."""

    def __init__(self, ref: _Ref, size: tuple, stride: tuple, rebuild) -> None:
        self.ref, self.size, self.stride, self.rebuild = ref, size, stride, rebuild

    def __reduce__(self):
        args = (self.ref, 0, self.size, self.stride, False, collections.OrderedDict())
        return self.rebuild, args


class _Evil:
    """An object whose unpickling would create a folder (it must never be rebuilt)."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def __reduce__(self):
        return os.mkdir, (str(self.path),)


def _fake_torch(monkeypatch):
    """Stand-in ``torch`` / ``torch._utils`` modules with the globals torch pickles."""
    torch = types.ModuleType("torch")
    utils = types.ModuleType("torch._utils")

    def _rebuild_tensor_v2(*args):  # never called: only its name is pickled
        raise AssertionError("the stand-in is only written")

    _rebuild_tensor_v2.__module__ = "torch._utils"
    _rebuild_tensor_v2.__qualname__ = "_rebuild_tensor_v2"
    utils._rebuild_tensor_v2 = _rebuild_tensor_v2
    torch.FloatStorage = type("FloatStorage", (), {"__module__": "torch"})
    torch._utils = utils
    monkeypatch.setitem(sys.modules, "torch", torch)
    monkeypatch.setitem(sys.modules, "torch._utils", utils)
    return torch


def _policy_pth(state: dict, monkeypatch, prefix: str = "archive") -> bytes:
    """``policy.pth`` bytes of a ``{name: array | object}`` state (arrays stored as float32)."""
    torch = _fake_torch(monkeypatch)
    refs: list[_Ref] = []

    class _Pickler(pickle.Pickler):
        def persistent_id(self, obj):
            if isinstance(obj, _Ref):
                return ("storage", torch.FloatStorage, obj.key, "cpu", obj.values.size)
            return None

    items = collections.OrderedDict()
    for i, (name, value) in enumerate(state.items()):
        if not isinstance(value, np.ndarray):
            items[name] = value
            continue
        stored = np.ascontiguousarray(value.T if value.ndim == 2 else value, dtype="<f4")
        ref = _Ref(str(1000 + i), stored.ravel())
        refs.append(ref)
        # 2-D tensors are stored transposed and read back through their stride (column-major)
        stride = (1, value.shape[0]) if value.ndim == 2 else (1,) * value.ndim
        items[name] = _Tensor(ref, value.shape, stride, torch._utils._rebuild_tensor_v2)
    buf = io.BytesIO()
    _Pickler(buf, protocol=2).dump(items)
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as z:
        z.writestr(f"{prefix}/data.pkl", buf.getvalue())
        for ref in refs:
            z.writestr(f"{prefix}/data/{ref.key}", ref.values.tobytes())
        z.writestr(f"{prefix}/version", "3\n")
    monkeypatch.delitem(sys.modules, "torch")
    monkeypatch.delitem(sys.modules, "torch._utils")
    return out.getvalue()


def _sb3_zip(path: Path, policy: bytes | None, data: dict | None = None) -> Path:
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("data", json.dumps(data or {"policy_kwargs": {}}))
        if policy is not None:
            z.writestr("policy.pth", policy)
    return path


def _mlp(n_in: int = 3, width: int = 5, hidden: int = 4, prefix: str = "policy_extractor"):
    """A random MLP state: ``hidden`` tanh layers of ``width``, then a 1-output action_net."""
    rng = np.random.default_rng(7)
    state, n = {"log_std": np.array([-2.0])}, n_in
    for i in range(hidden):
        state[f"{prefix}.policy_net.{2 * i}.weight"] = rng.normal(size=(width, n))
        state[f"{prefix}.policy_net.{2 * i}.bias"] = rng.normal(size=width)
        n = width
    state["action_net.weight"] = rng.normal(size=(1, n))
    state["action_net.bias"] = rng.normal(size=1)
    return {k: v.astype(np.float32).astype(np.float64) for k, v in state.items()}


# ---- a readable checkpoint --------------------------------------------------------------------


@pytest.mark.parametrize("prefix", ["policy_extractor", "mlp_extractor"])
def test_a_planted_policy_reads_back_exactly_and_runs_its_forward_pass(
    tmp_path, monkeypatch, prefix
):
    state = _mlp(prefix=prefix)
    path = _sb3_zip(tmp_path / "ok.zip", _policy_pth(state, monkeypatch, prefix="ckpt"))
    assert "torch" not in sys.modules
    read = read_state_dict(path)
    assert set(read) == set(state)
    for name, value in state.items():
        assert read[name].dtype == np.float64
        np.testing.assert_array_equal(read[name], value)  # float32 -> float64 is exact
    policy = load_policy(path, n_inputs=3)
    obs = np.array([[0.5, 0.4, 0.3], [0.0, 0.1, 2.0]])
    h = obs
    for i in range(4):
        w, b = (
            state[f"{prefix}.policy_net.{2 * i}.weight"],
            state[f"{prefix}.policy_net.{2 * i}.bias"],
        )
        h = np.tanh(h @ w.T + b)
    expected = h @ state["action_net.weight"].T + state["action_net.bias"]
    np.testing.assert_allclose(policy(obs), expected, rtol=0, atol=1e-12)
    assert policy.n_inputs == 3 and policy.source == str(path)


# ---- one-line errors naming the file ----------------------------------------------------------


def _one_line_naming(exc: pytest.ExceptionInfo, path: Path) -> str:
    message = str(exc.value)
    assert "\n" not in message and message.startswith(str(path))
    return message


def test_a_missing_file(tmp_path):
    path = tmp_path / "none.zip"
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert "no such checkpoint file" in _one_line_naming(exc, path)


def test_not_a_zip(tmp_path):
    path = tmp_path / "text.zip"
    path.write_text("not a zip")
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert "not a zip file" in _one_line_naming(exc, path)


def test_a_zip_without_policy_pth(tmp_path):
    path = _sb3_zip(tmp_path / "empty.zip", None)
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert "no policy.pth" in _one_line_naming(exc, path)


def test_a_policy_pth_that_is_not_a_torch_zip(tmp_path):
    path = _sb3_zip(tmp_path / "raw.zip", b"plain bytes")
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert "not a zip file" in _one_line_naming(exc, path)


def test_any_other_global_is_refused_and_never_called(tmp_path, monkeypatch):
    target = tmp_path / "created_by_unpickling"
    state = {**_mlp(), "payload": _Evil(target)}
    path = _sb3_zip(tmp_path / "evil.zip", _policy_pth(state, monkeypatch))
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert f"refers to {os.mkdir.__module__}.mkdir" in _one_line_naming(exc, path)
    assert not target.exists()


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda s: s.pop("action_net.weight"), "no action_net.weight/.bias"),
        (lambda s: [s.pop(k) for k in list(s) if ".policy_net.6." in k], "layers [0, 2, 4]"),
        (
            lambda s: s.update({"policy_extractor.policy_net.2.weight": np.ones((5, 4))}),
            "policy_extractor.policy_net.2.weight (5, 4)",
        ),  # fmt: skip
        (
            lambda s: s.update(
                {"action_net.weight": np.ones((2, 5)), "action_net.bias": np.ones(2)}
            ),
            "action_net has 2 outputs",
        ),  # fmt: skip
        (lambda s: [s.pop(k) for k in list(s) if "policy_net" in k], "no policy_extractor or"),
    ],
)
def test_an_unexpected_layer_layout(tmp_path, monkeypatch, change, words):
    state = _mlp()
    change(state)
    path = _sb3_zip(tmp_path / "layout.zip", _policy_pth(state, monkeypatch))
    with pytest.raises(CheckpointError) as exc:
        load_policy(path, n_inputs=3)
    message = _one_line_naming(exc, path)
    assert "unexpected layer layout" in message and words in message


def test_another_input_size(tmp_path, monkeypatch):
    path = _sb3_zip(tmp_path / "six.zip", _policy_pth(_mlp(n_in=6), monkeypatch))
    with pytest.raises(CheckpointError) as exc:
        load_policy(path, n_inputs=3)
    assert "takes 6 inputs (expected 3)" in _one_line_naming(exc, path)
    assert load_policy(path).n_inputs == 6  # without an expected size it reads


def test_another_activation_is_refused(tmp_path, monkeypatch):
    data = {"policy_kwargs": {"activation_fn": {":type:": "<class 'torch.nn.ReLU'>"}}}
    path = _sb3_zip(tmp_path / "relu.zip", _policy_pth(_mlp(), monkeypatch), data)
    with pytest.raises(CheckpointError) as exc:
        load_policy(path)
    assert "only tanh" in _one_line_naming(exc, path)
