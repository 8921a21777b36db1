"""--https's certificate: made once per address with openssl, kept, and a one-line answer without it."""

from __future__ import annotations

import shutil
import ssl

import pytest

from gesture_gym.classroom import tls
from gesture_gym.errors import UserError


@pytest.mark.skipif(shutil.which("openssl") is None, reason="the openssl command is absent")
def test_the_certificate_is_made_for_the_address_once_and_kept(tmp_path):
    cert, key = tls.self_signed("192.168.1.20", tmp_path)
    context = ssl.create_default_context(cafile=str(cert))
    assert context.cert_store_stats()["x509_ca"] == 1  # a certificate a client can be told to trust
    ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER).load_cert_chain(cert, key)  # the key is the certificate's
    decoded = ssl._ssl._test_decode_cert(str(cert))  # CPython's own reading of the certificate
    assert decoded["subjectAltName"] == (("IP Address", "192.168.1.20"),)  # what a browser checks
    before = cert.read_bytes()
    assert tls.self_signed("192.168.1.20", tmp_path) == (cert, key) and cert.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["192.168.1.20-cert.pem", "192.168.1.20-key.pem"]


def test_without_openssl_it_says_what_to_do_in_one_line(tmp_path, monkeypatch):
    monkeypatch.setattr(tls.shutil, "which", lambda name: None)
    with pytest.raises(UserError, match="--https needs the openssl command") as err:
        tls.self_signed("192.168.1.20", tmp_path)
    assert "--certfile cert.pem --keyfile key.pem" in str(err.value) and "\n" not in str(err.value)
    assert not any(tmp_path.iterdir())  # nothing half-made
