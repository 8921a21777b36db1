"""Synthesise the game's sounds into assets/sounds/ (16-bit mono WAV, 22050 Hz): no recordings, so
no licence question. Deterministic: the same numpy gives the same bytes.

`.venv/bin/python scripts/make_sounds.py [--out DIR]`
"""

from __future__ import annotations

import argparse
import io
import wave
from pathlib import Path

import numpy as np

RATE = 22050
C5, E5, G5, C6 = 523.25, 659.26, 783.99, 1046.5


def tone(freq: float | np.ndarray, seconds: float, attack: float = 0.005, release: float = 0.06,
         harmonics: tuple[float, ...] = (1.0, 0.3, 0.1)) -> np.ndarray:
    """A note (or a sweep, when `freq` is an array over the samples) with a soft attack and release."""
    n = round(seconds * RATE)
    f = np.broadcast_to(np.asarray(freq, np.float64), (n,))
    phase = 2 * np.pi * np.cumsum(f) / RATE
    wave_ = sum(a * np.sin((k + 1) * phase) for k, a in enumerate(harmonics)) / sum(harmonics)
    t = np.arange(n) / RATE
    env = np.minimum(1.0, t / attack) * np.clip((seconds - t) / release, 0.0, 1.0)
    return wave_ * env


def sweep(f0: float, f1: float, seconds: float) -> np.ndarray:
    """A glide from f0 to f1 Hz (geometric, as the ear hears pitch)."""
    n = round(seconds * RATE)
    return tone(f0 * (f1 / f0) ** (np.arange(n) / n), seconds, release=0.15)


def notes(*parts: tuple[float, float]) -> np.ndarray:
    return np.concatenate([tone(f, s) for f, s in parts])


SOUNDS = {
    "countdown": lambda: tone(880.0, 0.12),  # 3, 2, 1
    "go": lambda: tone(1318.5, 0.35, release=0.2),
    "fall": lambda: sweep(660.0, 165.0, 0.6),  # the pole fell / the pendulum dropped
    "swing_up": lambda: sweep(330.0, 990.0, 0.45),  # the pendulum reached the top
    "win": lambda: notes((C5, 0.11), (E5, 0.11), (G5, 0.11), (C6, 0.45)),
    "lose": lambda: np.concatenate([tone(f * (1 + 0.01 * np.sin(2 * np.pi * 6 * np.arange(
        round(s * RATE)) / RATE)), s, release=0.1) for f, s in ((392.0, 0.25), (370.0, 0.25),
                                                                (349.2, 0.25), (329.6, 0.6))]),
}


def wav_bytes(samples: np.ndarray, volume: float = 0.5) -> bytes:
    pcm = np.round(np.clip(samples, -1, 1) * volume * 32767).astype("<i2")
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(RATE)
        w.writeframes(pcm.tobytes())
    return buf.getvalue()


def make(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, make_samples in SOUNDS.items():
        path = out / f"{name}.wav"
        path.write_bytes(wav_bytes(make_samples()))
        paths.append(path)
    return paths


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "assets" / "sounds")
    paths = make(parser.parse_args().out)
    print("wrote " + ", ".join(p.name for p in paths) + f" to {paths[0].parent}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
