"""Naming a camera: an index, or a network stream's URL (a phone's MJPEG over HTTP, RTSP)."""

from __future__ import annotations

from gesture_gym.errors import UserError

STREAM_SCHEMES = ("http://", "https://", "rtsp://", "rtsps://")


def is_stream_url(spec: object) -> bool:
    """True for a network camera URL (MJPEG over HTTP as phone camera apps serve, or RTSP)."""
    return isinstance(spec, str) and spec.strip().lower().startswith(STREAM_SCHEMES)


def camera_spec(text: str) -> int | str:
    """`--camera`'s value: a camera index, or a stream URL (UserError for anything else)."""
    text = text.strip()
    if text.isdigit():
        return int(text)
    if is_stream_url(text):
        return text
    raise UserError(f"--camera {redact(text)!r}: give a camera index (0, 1, ...) or a stream URL "
                    "(http://PHONE-IP:8080/video, rtsp://...)")


URL_SHOWN = 120  # characters of a URL in names and messages: a 100 kB one is not echoed whole


def redact(url: str) -> str:
    """The URL without a user:password@ part, cut to URL_SHOWN characters, for names and messages."""
    scheme, sep, rest = url.partition("://")
    host, slash, path = rest.partition("/")
    shown = f"{scheme}{sep}{host.rpartition('@')[2]}{slash}{path}"
    return shown if len(shown) <= URL_SHOWN else f"{shown[:URL_SHOWN]}...({len(shown)} characters)"
