"""A self-signed certificate for the class server (`gesture-gym class --https`): browsers open a camera
only on https:// or localhost, so students on the room's network need the server on https.

Made once per address with the system's `openssl` and kept in the data folder, so a student who
accepted it once is not asked again by the next class on the same address.
"""

from __future__ import annotations

import ipaddress
import shutil
import subprocess
import tempfile
from pathlib import Path

from gesture_gym.errors import UserError
from gesture_gym.paths import data_dir

DAYS = 365
OPENSSL_STEP = ("openssl req -x509 -newkey rsa:2048 -nodes -days 365 -subj /CN=gesture-gym "
                "-addext subjectAltName=IP:ADDRESS -keyout key.pem -out cert.pem")


def _alt_name(host: str) -> str:
    try:
        ipaddress.ip_address(host)
    except ValueError:
        return f"DNS:{host}"
    return f"IP:{host}"


def self_signed(host: str, folder: Path | None = None) -> tuple[Path, Path]:
    """The certificate and key for `host` (made now if not kept yet), or a UserError saying what to do."""
    folder = folder or data_dir() / "class-tls"
    cert, key = folder / f"{host}-cert.pem", folder / f"{host}-key.pem"
    if cert.is_file() and key.is_file():
        return cert, key
    openssl = shutil.which("openssl")
    if openssl is None:
        raise UserError("--https needs the openssl command to make a certificate: install it, or make one "
                        f"with `{OPENSSL_STEP}` and give --certfile cert.pem --keyfile key.pem")
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder) as tmp:  # both files appear together, or neither
        new_cert, new_key = Path(tmp) / "cert.pem", Path(tmp) / "key.pem"
        command = [openssl, "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", str(DAYS),
                   "-subj", "/CN=gesture-gym class", "-addext", f"subjectAltName={_alt_name(host)}",
                   "-keyout", str(new_key), "-out", str(new_cert)]
        done = subprocess.run(command, capture_output=True, text=True, timeout=60)
        if done.returncode != 0 or not new_cert.is_file():
            why = (done.stderr.strip().splitlines() or ["no output"])[-1]
            raise UserError(f"openssl could not make a certificate ({why}): give --certfile and --keyfile")
        new_key.chmod(0o600)
        new_key.replace(key)
        new_cert.replace(cert)
    return cert, key
