"""A ReLU MLP and Adam in numpy with hand-written gradients: the DDPG update's fast path.

Every weight and bias is a view into one flat float32 array (and every gradient into another), so
Adam and the soft target update are a handful of whole-array operations. Weights use torch's
layout `(out, in)` and torch's default initialisation, so a policy file is a plain torch state dict.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence

import numpy as np
import torch

F32 = np.float32


@contextlib.contextmanager
def flush_denormals() -> Iterator[None]:
    """Treat denormal floats as zero in this thread (numpy and torch) inside; off again after.

    Adam's moments for dead ReLU units decay towards zero geometrically; once they are denormal,
    every whole-array operation on them runs several times slower.
    """
    supported = torch.set_flush_denormal(True)
    try:
        yield
    finally:
        if supported:
            torch.set_flush_denormal(False)


class MLP:
    """`sizes[0] -> sizes[1] -> ... -> sizes[-1]`, ReLU between layers, a linear output."""

    def __init__(self, sizes: Sequence[int], rng: np.random.Generator | None = None) -> None:
        self.sizes = tuple(int(s) for s in sizes)
        if len(self.sizes) < 2 or min(self.sizes) < 1:
            raise ValueError(f"an MLP needs at least two positive layer sizes, got {sizes}")
        pairs = list(zip(self.sizes[:-1], self.sizes[1:], strict=True))
        n = sum(o * i + o for i, o in pairs)
        self.flat = np.zeros(n, F32)
        self.grad = np.zeros(n, F32)
        self._scratch = np.zeros(n, F32)
        self.weights: list[np.ndarray] = []
        self.biases: list[np.ndarray] = []
        self.grad_weights: list[np.ndarray] = []
        self.grad_biases: list[np.ndarray] = []
        off = 0
        for i, o in pairs:
            for params, grads, shape in (
                (self.weights, self.grad_weights, (o, i)),
                (self.biases, self.grad_biases, (o,)),
            ):
                k = math.prod(shape)
                params.append(self.flat[off : off + k].reshape(shape))
                grads.append(self.grad[off : off + k].reshape(shape))
                off += k
        if rng is not None:
            self.init(rng)
        self._acts: dict[int, list[np.ndarray]] = {}
        self._deltas: dict[int, list[np.ndarray]] = {}

    @property
    def n_layers(self) -> int:
        return len(self.weights)

    def init(self, rng: np.random.Generator) -> None:
        """torch.nn.Linear's default: weight and bias ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in))."""
        for w, b in zip(self.weights, self.biases, strict=True):
            bound = 1.0 / math.sqrt(w.shape[1])
            w[...] = rng.uniform(-bound, bound, w.shape)
            b[...] = rng.uniform(-bound, bound, b.shape)

    def _buffers(self, batch: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
        if batch not in self._acts:
            self._acts[batch] = [np.empty((batch, o), F32) for o in self.sizes[1:]]
            self._deltas[batch] = [np.empty((batch, i), F32) for i in self.sizes[:-1]]
        return self._acts[batch], self._deltas[batch]

    def forward(self, x: np.ndarray) -> np.ndarray:
        """Outputs for the rows of `x`, keeping the activations for `backward` (reused buffers).

        The returned array is overwritten by the next forward with the same batch size.
        """
        acts, _ = self._buffers(x.shape[0])
        h = x
        last = self.n_layers - 1
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            out = acts[k]
            np.matmul(h, w.T, out=out)
            out += b
            if k < last:
                np.maximum(out, 0.0, out=out)
            h = out
        return h

    def backward(
        self, x: np.ndarray, grad_out: np.ndarray, weights: bool = True, input_grad: bool = True
    ) -> np.ndarray | None:
        """Back-propagate d(loss)/d(output) through the last `forward(x)`; returns d(loss)/dx
        (None without `input_grad`).

        With `weights`, writes the parameter gradients into `self.grad` (overwriting it).
        """
        acts, deltas = self._buffers(x.shape[0])
        d = grad_out
        for k in range(self.n_layers - 1, -1, -1):
            h_in = acts[k - 1] if k > 0 else x
            if weights:
                np.matmul(d.T, h_in, out=self.grad_weights[k])
                np.sum(d, axis=0, out=self.grad_biases[k])
            if k == 0 and not input_grad:
                return None
            dx = deltas[k]
            np.matmul(d, self.weights[k], out=dx)
            if k > 0:
                dx *= h_in > 0
            d = dx
        return d

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """A fresh output array for the rows of `x` (no state kept: for acting)."""
        h = np.asarray(x, dtype=F32)
        last = self.n_layers - 1
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            h = h @ w.T + b
            if k < last:
                np.maximum(h, 0.0, out=h)
        return h

    def soft_update(self, source: MLP, tau: float) -> None:
        """Polyak averaging: `self = (1 - tau) * self + tau * source`."""
        self.flat *= F32(1.0 - tau)
        np.multiply(source.flat, F32(tau), out=self._scratch)
        self.flat += self._scratch

    def copy_from(self, source: MLP) -> None:
        self.flat[...] = source.flat

    def state_dict(self, prefix: str = "net.") -> dict[str, torch.Tensor]:
        """torch.nn.Sequential(Linear, ReLU, Linear, ...) key names: net.0.weight, net.2.weight..."""
        out: dict[str, torch.Tensor] = {}
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            out[f"{prefix}{2 * k}.weight"] = torch.from_numpy(w.copy())
            out[f"{prefix}{2 * k}.bias"] = torch.from_numpy(b.copy())
        return out

    def load_state_dict(self, state: dict[str, torch.Tensor], prefix: str = "net.") -> None:
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            for name, dst in ((f"{prefix}{2 * k}.weight", w), (f"{prefix}{2 * k}.bias", b)):
                src = state[name]
                if tuple(src.shape) != dst.shape:
                    raise ValueError(f"{name}: shape {tuple(src.shape)}, expected {dst.shape}")
                dst[...] = src.detach().cpu().numpy()


class Adam:
    """torch.optim.Adam's update (no weight decay, no amsgrad) on one MLP's flat arrays."""

    def __init__(
        self, net: MLP, lr: float, betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8
    ) -> None:
        self.net = net
        self.lr = lr
        self.beta1, self.beta2 = betas
        self.eps = eps
        self.t = 0
        self.m = np.zeros_like(net.flat)
        self.v = np.zeros_like(net.flat)
        self._tmp = np.zeros_like(net.flat)

    def step(self) -> None:
        """Apply `net.grad` to `net.flat`."""
        self.t += 1
        g, m, v, tmp = self.net.grad, self.m, self.v, self._tmp
        b1, b2 = self.beta1, self.beta2
        m *= F32(b1)
        np.multiply(g, F32(1.0 - b1), out=tmp)
        m += tmp
        v *= F32(b2)
        np.multiply(g, g, out=tmp)
        tmp *= F32(1.0 - b2)
        v += tmp
        np.sqrt(v, out=tmp)
        tmp *= F32(1.0 / math.sqrt(1.0 - b2**self.t))
        tmp += F32(self.eps)
        np.divide(m, tmp, out=tmp)
        tmp *= F32(self.lr / (1.0 - b1**self.t))
        self.net.flat -= tmp

    def state_dict(self) -> dict[str, object]:
        return {"t": self.t, "m": torch.from_numpy(self.m.copy()), "v": torch.from_numpy(self.v.copy())}

    def load_state_dict(self, state: dict) -> None:
        self.t = int(state["t"])
        self.m[...] = state["m"].numpy()
        self.v[...] = state["v"].numpy()
