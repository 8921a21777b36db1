"""Frame sources on the real clips: metadata, RGB order, mirroring, times, bad input, the camera."""

from __future__ import annotations

import itertools
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.vision import camera, frames
from gesture_gym.vision.camera import CameraSource, list_cameras, open_source
from gesture_gym.vision.frames import CameraStalled, Frame, FrameSource, ImageSource, VideoSource

VIDEOS = ["one_hand_sweep.mp4", "one_hand_roll.mp4", "one_hand_appear_disappear.mp4",
          "two_hands.mp4", "one_hand_open_close.mp4", "one_hand_steady.mp4", "no_hand_qrcode.mp4"]
STILLS = ["still_thumb_up.jpg", "still_one_hand.jpg", "still_two_hands.jpg", "still_no_hand.jpg"]


def first_bgr(path: Path, n: int = 1) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(path))
    out = [cap.read()[1] for _ in range(n)]
    cap.release()
    return out


@pytest.mark.parametrize("name", VIDEOS)
def test_video_metadata_and_times_match_manifest(media: Path, manifest: dict, name: str) -> None:
    info = manifest[name]
    with VideoSource(media / name, mirror=False) as src:
        assert isinstance(src, FrameSource)
        assert (src.width, src.height) == (info["width"], info["height"])
        assert src.fps == pytest.approx(info["fps"], abs=1e-3)
        assert src.frame_count == info["frames"]
        assert src.name == name and not src.mirror
        n = 0
        for f in src:
            assert f.index == n and f.t == n / src.fps  # from the index, never the container clock
            n += 1
        assert f.rgb.shape == (info["height"], info["width"], 3)
        assert f.rgb.dtype == np.uint8 and f.rgb.flags.c_contiguous
    assert n == info["frames"]


def test_video_rgb_order_and_mirror(media: Path) -> None:
    path = media / "one_hand_sweep.mp4"
    bgr0, bgr1 = first_bgr(path, 2)
    with VideoSource(path, mirror=False) as plain, VideoSource(path) as mirrored:
        assert mirrored.mirror  # the default: selfie view
        p = iter(plain)
        m = iter(mirrored)
        for bgr in (bgr0, bgr1):
            fp, fm = next(p), next(m)
            np.testing.assert_array_equal(fp.rgb, bgr[:, :, ::-1])
            np.testing.assert_array_equal(fm.rgb, bgr[:, ::-1, ::-1])
            assert fm.rgb.flags.c_contiguous


def test_video_iterates_again_from_the_start(media: Path) -> None:
    with VideoSource(media / "no_hand_qrcode.mp4") as src:
        first = [f.rgb for f, _ in zip(src, range(3), strict=False)]
        again = [f for f, _ in zip(src, range(3), strict=False)]
        assert [f.index for f in again] == [0, 1, 2]
        for a, b in zip(first, again, strict=True):
            np.testing.assert_array_equal(a, b.rgb)


def test_image_source_repeats_at_fps_with_own_copies(media: Path, manifest: dict) -> None:
    info = manifest["still_thumb_up.jpg"]
    bgr = cv2.imread(str(media / "still_thumb_up.jpg"))
    with ImageSource(media / "still_thumb_up.jpg", fps=10.0, repeat=3) as src:
        assert (src.width, src.height, src.frame_count, src.fps) == (
            info["width"], info["height"], 3, 10.0)
        got = list(src)
    assert [f.t for f in got] == [0.0, 0.1, 0.2] and [f.index for f in got] == [0, 1, 2]
    np.testing.assert_array_equal(got[0].rgb, bgr[:, ::-1, ::-1])  # mirrored by default
    got[0].rgb[:] = 0  # drawing on one frame leaves the others alone
    np.testing.assert_array_equal(got[1].rgb, bgr[:, ::-1, ::-1])
    with ImageSource(media / "still_thumb_up.jpg", mirror=False) as src:
        (only,) = list(src)
    assert only.t == 0.0 and src.fps == 30.0
    np.testing.assert_array_equal(only.rgb, bgr[:, :, ::-1])


def test_open_source_picks_by_spec(media: Path, tmp_path: Path) -> None:
    upper = tmp_path / "HAND.JPG"
    upper.write_bytes((media / "still_one_hand.jpg").read_bytes())
    assert isinstance(open_source(upper), ImageSource)
    assert isinstance(open_source(str(media / "two_hands.mp4")), VideoSource)
    src = open_source(media / "two_hands.mp4", mirror=False)
    assert isinstance(src, VideoSource) and not src.mirror
    src.close()
    for spec in (97, "97"):
        with pytest.raises(UserError, match=r"camera 97 did not open: run `gesture-gym cameras`"):
            open_source(spec)


# -- bad input -------------------------------------------------------------------------------

def test_missing_files_say_not_found(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="not found: check the path"):
        VideoSource(tmp_path / "nope.mp4")
    with pytest.raises(UserError, match="not found"):
        open_source(tmp_path / "nope.png")
    with pytest.raises(UserError, match="is not a file"):
        VideoSource(tmp_path)


def test_text_file_renamed_is_refused(tmp_path: Path) -> None:
    fake = tmp_path / "notes.mp4"
    fake.write_text("these are my notes\n" * 50)
    with pytest.raises(UserError, match="is not a video OpenCV can decode") as err:
        VideoSource(fake)
    assert "\n" not in str(err.value)
    fake_img = tmp_path / "notes.png"
    fake_img.write_text("not a picture")
    with pytest.raises(UserError, match="is not an image OpenCV can read"):
        open_source(fake_img)


@pytest.mark.parametrize(("name", "keep"), [
    ("one_hand_sweep.mp4", 200_000),  # index (moov) at the end: cut off
    ("one_hand_steady.mp4", 9_000),  # index first ("faststart"): opens, first frame cut off
])
def test_truncated_mp4_is_refused_at_open(media: Path, tmp_path: Path, name: str,
                                          keep: int) -> None:
    cut = tmp_path / f"cut_{name}"
    cut.write_bytes((media / name).read_bytes()[:keep])
    with pytest.raises(UserError, match="damaged, truncated or not a video"):
        VideoSource(cut)


@pytest.mark.parametrize("fps", [0.0, math.nan, -5.0])
def test_video_without_frame_rate_is_refused(media: Path, monkeypatch: pytest.MonkeyPatch,
                                             fps: float) -> None:
    # FFmpeg makes up 25 fps for files that say 0, so the container's answer is stubbed here.
    real_open = frames._open_video

    class NoRate:
        def __init__(self, cap: cv2.VideoCapture):
            self.cap = cap

        def get(self, prop: int) -> float:
            return fps if prop == cv2.CAP_PROP_FPS else self.cap.get(prop)

        def release(self) -> None:
            self.cap.release()

    def fake_open(path: Path):
        cap, first = real_open(path)
        return NoRate(cap), first

    monkeypatch.setattr(frames, "_open_video", fake_open)
    with pytest.raises(UserError, match="does not say its frame rate: re-encode"):
        VideoSource(media / "no_hand_qrcode.mp4")


def test_image_source_rejects_bad_settings(media: Path) -> None:
    with pytest.raises(UserError, match="positive"):
        ImageSource(media / "still_thumb_up.jpg", fps=0)
    with pytest.raises(UserError, match="at least once"):
        ImageSource(media / "still_thumb_up.jpg", repeat=0)


# -- camera (this machine has none: a stand-in capture serves a real clip's frames) ----------

class ClipCamera:
    """Stands in for cv2.VideoCapture(index): real frames from a clip at `fps`, then nothing."""

    def __init__(self, clip: Path, fps: float = 100.0, frames_to_send: int = 10**9):
        self.cap = cv2.VideoCapture(str(clip))
        self.period = 1.0 / fps
        self.left = frames_to_send
        self.released = threading.Event()

    def get(self, prop: int) -> float:
        return 30.0 if prop == cv2.CAP_PROP_FPS else 0.0

    def read(self) -> tuple[bool, np.ndarray | None]:
        time.sleep(self.period)
        if self.left <= 0:
            return False, None
        ok, bgr = self.cap.read()
        if not ok:
            self.cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
            ok, bgr = self.cap.read()
        self.left -= 1
        return ok, bgr

    def release(self) -> None:
        self.released.set()
        self.cap.release()


def use_camera(monkeypatch: pytest.MonkeyPatch, cams: dict[int, ClipCamera]) -> None:
    monkeypatch.setattr(camera, "_open_camera", lambda index, w, h: cams.get(index))


def test_camera_yields_each_new_frame_once_then_reports_a_stall(
        media: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    cam = ClipCamera(media / "one_hand_sweep.mp4", fps=100.0, frames_to_send=40)
    use_camera(monkeypatch, {0: cam})
    src = CameraSource(0, timeout=0.5)
    try:
        assert (src.width, src.height, src.frame_count, src.fps) == (640, 360, None, 30.0)
        assert src.name == "camera 0" and src.mirror
        got: list[Frame] = []
        with pytest.raises(CameraStalled):
            for f in src:
                got.append(f)
                if len(got) % 5 == 0:
                    time.sleep(0.05)  # a slow consumer: frames captured meanwhile are skipped
        idx = [f.index for f in got]
        assert idx == sorted(set(idx)) and len(idx) >= 5
        assert max(idx) == 39  # the newest frame is never lost
        assert len(idx) < 40  # older frames were dropped, not queued
        ts = [f.t for f in got]
        assert all(b > a for a, b in itertools.pairwise(ts)) and ts[0] >= 0
        newest = src.latest()
        assert newest is not None and newest.index == 39
        assert got[0].rgb.shape == (360, 640, 3) and got[0].rgb.flags.c_contiguous
    finally:
        src.close()
    assert cam.released.is_set() and not src._thread.is_alive()


def test_camera_frames_are_mirrored_rgb(media: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    clip = media / "no_hand_qrcode.mp4"  # a static page: every frame looks alike
    (bgr,) = first_bgr(clip)
    use_camera(monkeypatch, {1: ClipCamera(clip, frames_to_send=1)})
    with CameraSource(1, timeout=0.3) as src:
        frame = next(iter(src))
        np.testing.assert_array_equal(frame.rgb, bgr[:, ::-1, ::-1])


def test_camera_that_opens_but_sends_nothing(media: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    use_camera(monkeypatch, {0: ClipCamera(media / "two_hands.mp4", frames_to_send=0)})
    with pytest.raises(UserError, match="opened but sent no picture"):
        CameraSource(0, timeout=0.2)


def test_list_cameras_keeps_only_those_that_deliver(media: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    clip = media / "two_hands.mp4"
    use_camera(monkeypatch, {1: ClipCamera(clip), 2: ClipCamera(clip, frames_to_send=0)})
    assert list_cameras(4) == [1]


def test_cameras_command(media: Path, monkeypatch: pytest.MonkeyPatch,
                         capsys: pytest.CaptureFixture[str]) -> None:
    use_camera(monkeypatch, {})
    assert main(["cameras"]) == 0
    assert "no camera delivered a picture" in capsys.readouterr().out
    use_camera(monkeypatch, {3: ClipCamera(media / "two_hands.mp4")})
    assert main(["cameras"]) == 0
    assert "camera 3: 640x360" in capsys.readouterr().out


def test_real_camera_index_that_does_not_open() -> None:
    with pytest.raises(UserError) as err:
        CameraSource(97)
    assert str(err.value) == ("camera 97 did not open: run `gesture-gym cameras` to list the "
                              "cameras that work, or use --video FILE")


# Hardening: #30 class 11: what reaches the terminal. OpenCV's
# warnings (a stream's "Stream timeout triggered") stay off it, a 100 kB URL is not echoed whole, folder
# entries that are not plain files are listed as skipped, and names with terminal escape codes are printed
# escaped.


REPO = Path(__file__).resolve().parents[2]


@pytest.mark.hardening
def test_opencv_warnings_stay_off_the_terminal() -> None:
    """cv2 logs its warnings (the reconnect's "Stream timeout triggered after 30000 ms" among them)
    from any thread at any time: the level is set once, when the vision package loads."""
    code = "import gesture_gym.vision.frames, cv2; cv2.imread('/no/such/picture.png')"
    env = {k: v for k, v in os.environ.items() if k != "GESTURE_GYM_VERBOSE"}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO,
                         env=env)
    assert run.returncode == 0 and "WARN" not in run.stderr, run.stderr


# Hardening: #10 class 5: a video damaged or cut in the middle is
# noticed (frames read against the container's count), in one line, and FFmpeg's complaints stay off the
# terminal.


def _clip(path: Path, fourcc: str, frames: int = 60) -> bytes:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*fourcc), 30, (160, 120))
    rng = np.random.default_rng(0)
    for i in range(frames):
        img = rng.integers(0, 255, (120, 160, 3), dtype=np.uint8)
        cv2.putText(img, str(i), (20, 80), cv2.FONT_HERSHEY_SIMPLEX, 2, (255, 255, 255), 3)
        writer.write(img)
    writer.release()
    return path.read_bytes()


@pytest.fixture(params=["cut", "corrupt"])
def damaged(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    """An AVI cut in half (its header still lists 60 frames), or an MP4 with garbage mid-stream."""
    if request.param == "cut":
        data = _clip(tmp_path / "whole.avi", "MJPG")
        path = tmp_path / "cut.avi"
        path.write_bytes(data[: len(data) // 2])
    else:
        data = bytearray(_clip(tmp_path / "whole.mp4", "mp4v"))
        mid, n = len(data) // 2, len(data) // 8
        data[mid: mid + n] = np.random.default_rng(1).integers(0, 255, n, dtype=np.uint8).tobytes()
        path = tmp_path / "corrupt.mp4"
        path.write_bytes(bytes(data))
    return path


@pytest.mark.hardening
def test_a_damaged_video_is_reported_as_partial(damaged: Path, capfd: pytest.CaptureFixture[str]) -> None:
    source = VideoSource(damaged)
    read = sum(1 for _ in source)
    assert source.frame_count == 60 and 0 < read < 60
    assert source.partial and source.frames_read == read
    line = source.damage_line()
    assert "\n" not in line and f"{read} of the 60 frames" in line and str(damaged) in line
    if os.environ.get("GESTURE_GYM_VERBOSE", "") in ("", "0"):
        assert capfd.readouterr().err == ""  # no decoder chatter on the terminal


@pytest.mark.hardening
def test_a_whole_video_is_not_partial(tmp_path: Path) -> None:
    _clip(tmp_path / "whole.mp4", "mp4v")
    source = VideoSource(tmp_path / "whole.mp4")
    assert sum(1 for _ in source) == 60 and source.frames_read == 60 and not source.partial


@pytest.mark.hardening
def test_a_pass_stopped_early_by_the_reader_is_not_partial(tmp_path: Path) -> None:
    """Only a pass that reached the end of the stream counts (replay --seconds stops early)."""
    _clip(tmp_path / "whole.mp4", "mp4v")
    source = VideoSource(tmp_path / "whole.mp4")
    for frame in source:
        if frame.index == 10:
            break
    source.close()
    assert source.frames_read is None and not source.partial


class BufferingCamera(ClipCamera):
    """A webcam's driver: while nobody reads, up to `buffers` frames wait in its queue; a grab
    takes a queued frame at once, else waits for the next one."""

    def __init__(self, clip: Path, buffers: int = 4) -> None:
        super().__init__(clip, fps=30.0)
        self.buffers, self.last = buffers, time.monotonic()
        self.grabs: list[float] = []  # how long each grab waited

    def _queued(self) -> int:
        return min(self.buffers, int((time.monotonic() - self.last) / self.period))

    def grab(self) -> bool:
        start, queued = time.monotonic(), self._queued()
        if queued:  # one taken; the driver dropped what did not fit its buffers
            self.last = start - (queued - 1) * self.period
        else:
            time.sleep(self.period)
            self.last = time.monotonic()
        self.grabs.append(time.monotonic() - start)
        return True

    def read(self) -> tuple[bool, np.ndarray | None]:
        ok, bgr = super().read()
        self.last = time.monotonic()
        return ok, bgr


def test_an_idle_webcam_reads_nothing_then_drops_what_it_queued(
        media: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """While T trains a webcam is not read; wanted again, the frames its driver queued meanwhile
    are taken off (not handed on) until one has to be waited for: the next frame is live."""
    cam = BufferingCamera(media / "one_hand_sweep.mp4")
    use_camera(monkeypatch, {0: cam})
    with CameraSource(0, timeout=0.5) as src:
        time.sleep(0.3)
        src.idle.set()
        time.sleep(0.2)
        before, reads = src.latest().index, cam.left
        time.sleep(0.8)
        assert src.latest().index == before and cam.left == reads  # nothing read while idle
        src.idle.clear()
        time.sleep(0.3)
        fresh = src.latest().index
    waits = cam.grabs
    assert len(waits) == cam.buffers + 1  # the four queued, then one that had to be waited for
    assert all(w < 0.01 for w in waits[:-1]) and waits[-1] >= 0.5 * cam.period
    assert fresh >= before + 3  # reading goes on at the camera's pace
