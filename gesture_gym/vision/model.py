"""Where the hand model comes from: --model, $GESTURE_GYM_MODEL, the cache, the bundled copy, a download,
or PyPI."""

from __future__ import annotations

import hashlib
import io
import os
import subprocess
import sys
import tempfile
import urllib.error
import urllib.request
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

from gesture_gym.atomic import write_bytes
from gesture_gym.errors import UserError
from gesture_gym.paths import cache_dir
from gesture_gym.resources import HAND_MODEL, assets_dir

MODEL_URL = (
    "https://storage.googleapis.com/mediapipe-models/hand_landmarker/hand_landmarker/float16/"
    "latest/hand_landmarker.task"
)
MEMBERS = {
    "hand_detector.tflite": "1b14e9422c6ad006cde6581a46c8b90dd573c07ab7f3934b5589e7cea3f89a54",
    "hand_landmarks_detector.tflite":
        "11c272b891e1a99ab034208e23937a8008388cf11ed2a9d776ed3d01d0ba00e3",
}
# The last mediapipe wheel on PyPI that ships the model files, and where they sit in it.
WHEEL_SPEC = "mediapipe==0.10.21"
WHEEL_MEMBERS = {
    "hand_detector.tflite": "mediapipe/modules/palm_detection/palm_detection_full.tflite",
    "hand_landmarks_detector.tflite": "mediapipe/modules/hand_landmark/hand_landmark_full.tflite",
}
ENV_VAR = "GESTURE_GYM_MODEL"
CACHE_NAME = "hand_landmarker.task"
DOWNLOAD_TIMEOUT = 10.0  # seconds per network operation
PIP_TIMEOUT = 600.0  # seconds for the whole wheel download
GET_A_MODEL = "run `gesture-gym model` to fetch one, or pass --model PATH"
NOT_A_MODEL = f"is not a MediaPipe hand model bundle: {GET_A_MODEL}"
NO_MODEL = (
    "no hand model: could not download it or build it from PyPI; download hand_landmarker.task "
    "by hand and pass --model PATH or set GESTURE_GYM_MODEL"
)


@dataclass(frozen=True)
class ModelChoice:
    """The model found: its file, where it came from, and its bytes."""

    path: Path
    source: str  # "--model" | "GESTURE_GYM_MODEL" | "cache" | "bundled" | "download" | "PyPI wheel"
    data: bytes


def cached_model_path() -> Path:
    """Where the fetched model is kept."""
    return cache_dir() / CACHE_NAME


def bundled_model_path() -> Path:
    """The copy shipped with the app (assets/hand_landmarker.task)."""
    return assets_dir() / HAND_MODEL


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def bundle_members(data: bytes, name: str = "the model") -> dict[str, str]:
    """{member name: sha256} of a zip bundle; UserError when `data` is not a readable zip."""
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as zf:
            return {info.filename: sha256(zf.read(info)) for info in zf.infolist()
                    if not info.is_dir()}
    except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, EOFError, zlib.error,
            NotImplementedError, ValueError):
        raise UserError(f"{name} {NOT_A_MODEL}") from None


def member_status(data: bytes) -> dict[str, str]:
    """Each expected member: "ok" (sha256 matches), "differs" or "missing"."""
    found = bundle_members(data)
    return {m: ("missing" if m not in found else "ok" if found[m] == h else "differs")
            for m, h in MEMBERS.items()}


def check_bundle(data: bytes, *, name: str = "the model", strict: bool = True) -> None:
    """UserError unless `data` is a zip of exactly the two expected members with their sha256.

    With strict=False only the two members' presence is checked (a user's own bundle).
    """
    found = bundle_members(data, name)
    missing = sorted(set(MEMBERS) - set(found))
    if missing or (strict and set(found) != set(MEMBERS)):
        held = ", ".join(sorted(found)) or "nothing"
        raise UserError(f"{name} {NOT_A_MODEL} (it holds {held})")
    if strict:
        differ = sorted(m for m, h in MEMBERS.items() if found[m] != h)
        if differ:
            raise UserError(
                f"{name} holds other model files than expected ({', '.join(differ)} differ): "
                "run `gesture-gym model --rebuild`, or pass --model PATH to use it anyway"
            )


def build_bundle_from_wheel(wheel: Path) -> bytes:
    """The hand_landmarker.task bundle (ZIP_STORED, fixed timestamps) from the mediapipe wheel."""
    wheel = Path(wheel)
    try:
        with zipfile.ZipFile(wheel) as zf:
            parts = {}
            for member, src in WHEEL_MEMBERS.items():
                try:
                    parts[member] = zf.read(src)
                except KeyError:
                    raise UserError(
                        f"{wheel.name} has no {src}: it must be the {WHEEL_SPEC} wheel"
                    ) from None
    except (zipfile.BadZipFile, OSError, EOFError, zlib.error):
        raise UserError(f"{wheel} is not a readable wheel: download {WHEEL_SPEC} again") from None
    for member, data in parts.items():
        if sha256(data) != MEMBERS[member]:
            raise UserError(
                f"{WHEEL_MEMBERS[member]} in {wheel.name} is not the expected model file: "
                f"use the {WHEEL_SPEC} wheel from PyPI"
            )
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_STORED) as zf:
        for member in MEMBERS:
            info = zipfile.ZipInfo(member, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_STORED
            info.external_attr = 0o644 << 16
            zf.writestr(info, parts[member])
    return out.getvalue()


def _say(progress: bool, message: str) -> None:
    if progress:
        sys.stderr.write(message + "\n")
        sys.stderr.flush()


def download_official(timeout: float = DOWNLOAD_TIMEOUT, progress: bool = False) -> bytes | None:
    """The official bundle from MODEL_URL, checked; None when unreachable or not the bundle."""
    _say(progress, f"downloading the hand model from {MODEL_URL} ...")
    request = urllib.request.Request(MODEL_URL, headers={"User-Agent": "gesture-gym"})
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            data = response.read(64 << 20)
    except (OSError, ValueError) as exc:  # URLError, timeouts and HTTP errors are OSErrors
        _say(progress, f"  not reachable ({getattr(exc, 'reason', exc)})")
        return None
    try:
        check_bundle(data, name="the download")
    except UserError as exc:
        _say(progress, f"  refused: {exc}")
        return None
    return data


def download_wheel(dest: Path, progress: bool = False) -> Path | None:
    """Fetch the mediapipe==0.10.21 wheel (any platform's: the model files are the same) with pip."""
    _say(progress, f"fetching the {WHEEL_SPEC} wheel from PyPI (about 36 MB) with pip ...")
    cmd = [
        sys.executable, "-m", "pip", "download", WHEEL_SPEC, "--no-deps", "--only-binary=:all:",
        "--platform", "manylinux_2_28_x86_64", "--python-version", "3.11",
        "--implementation", "cp", "--abi", "cp311", "-d", str(dest),
        "--disable-pip-version-check", "--no-input", "--timeout", "15", "--retries", "2",
        "--quiet", "--progress-bar", "off",
    ]
    try:
        done = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                              timeout=PIP_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        _say(progress, f"  pip failed: {exc}")
        return None
    wheels = sorted(dest.glob("mediapipe-0.10.21-*.whl"))
    if done.returncode != 0 or not wheels:
        errors = [line for line in done.stderr.splitlines() if line.startswith("ERROR")]
        _say(progress, f"  pip failed (exit {done.returncode}): {(errors or ['no wheel'])[-1]}")
        return None
    return wheels[0]


def build_from_pypi(progress: bool = False) -> bytes | None:
    """The bundle built from the PyPI wheel, or None when the wheel cannot be had."""
    with tempfile.TemporaryDirectory(prefix="gesture-gym-wheel-") as tmp:
        wheel = download_wheel(Path(tmp), progress)
        if wheel is None:
            return None
        _say(progress, f"building the bundle from {wheel.name} ...")
        return build_bundle_from_wheel(wheel)


def fetch_model(progress: bool = False) -> ModelChoice:
    """Download or build the model now and keep it in the cache (replacing what was there)."""
    source, data = "download", download_official(progress=progress)
    if data is None:
        source, data = "PyPI wheel", build_from_pypi(progress)
    if data is None:
        raise UserError(NO_MODEL)
    path = cached_model_path()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_bytes(path, data)
    except OSError as exc:
        raise UserError(
            f"cannot keep the hand model in {path.parent} ({exc.strerror or exc}): "
            "set GESTURE_GYM_CACHE to a folder you can write"
        ) from None
    _say(progress, f"hand model saved to {path}")
    return ModelChoice(path, source, data)


def _read_user_model(path: str | Path, source: str) -> ModelChoice:
    fix = ("run `gesture-gym model` to fetch one, or pass --model PATH of a hand_landmarker.task"
           if source == "--model" else f"fix or unset {ENV_VAR}")
    p = Path(path).expanduser()
    if not p.is_file():
        raise UserError(f"model file {p} (from {source}) not found: {fix}")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read model file {p} ({exc.strerror or exc}): {fix}") from None
    try:
        check_bundle(data, name=str(p), strict=False)
    except UserError:
        raise UserError(f"{p} (from {source}) is not a MediaPipe hand model bundle: {fix}") from None
    return ModelChoice(p, source, data)


def _bundled(progress: bool) -> ModelChoice | None:
    """The shipped copy, checked; None (and a word why) when the install lacks it or it is damaged."""
    try:
        path = bundled_model_path()
    except UserError:
        return None
    try:
        data = path.read_bytes()
        check_bundle(data, name=str(path))
    except OSError:
        return None
    except UserError:
        _say(progress, f"the bundled model {path} is damaged: reinstall gesture-gym; fetching one")
        return None
    return ModelChoice(path, "bundled", data)


def find_model(path: str | Path | None = None, *, download: bool = True, progress: bool = False,
               refresh: bool = False) -> ModelChoice:
    """The model by the order: `path` > $GESTURE_GYM_MODEL > cache > bundled > download > PyPI wheel.

    `refresh` skips the cache and the bundled copy (and replaces the cache); `download=False` never
    touches the network. The bundled copy makes an installed app work with no network at all.
    """
    if path is not None and str(path) != "":
        return _read_user_model(path, "--model")
    if env := os.environ.get(ENV_VAR):
        return _read_user_model(env, ENV_VAR)
    cached = cached_model_path()
    damaged = False
    if not refresh and cached.is_file():
        data = cached.read_bytes()
        try:
            check_bundle(data, name=str(cached))
            return ModelChoice(cached, "cache", data)
        except UserError:
            damaged = True
            _say(progress, f"the cached model {cached} is damaged: skipping it "
                           "(`gesture-gym model --rebuild` replaces it)")
    if not refresh and (bundled := _bundled(progress)) is not None:
        return bundled
    if not download:
        if damaged:
            raise UserError(f"the cached model {cached} is damaged: run `gesture-gym model --rebuild`")
        raise UserError(
            "no hand model in the cache: run `gesture-gym model` (needs the network), "
            "or pass --model PATH or set GESTURE_GYM_MODEL"
        )
    return fetch_model(progress)


def resolve_model(path: str | Path | None = None, *, download: bool = True,
                  progress: bool = False) -> Path:
    """The model's file (see `find_model` for the order)."""
    return find_model(path, download=download, progress=progress).path


def load_model(path: str | Path | None = None) -> bytes:
    """The model's bytes, checked to be a hand model bundle."""
    return find_model(path, progress=True).data
