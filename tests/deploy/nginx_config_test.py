#!/usr/bin/env python3
"""deploy/nginx/icedem.conf through `nginx -t` (Debian's nginx), its upstreams made
loopback ports, and its promises read back: three servers with passive health
(max_fails), failed attempts passed on for idempotent requests only (no
`non_idempotent`), 503 not counted as a failure. Skipped (exit 77) without nginx.

usage: nginx_config_test.py PATH/TO/deploy/nginx/icedem.conf
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nginx_config import nginx_binary, render  # noqa: E402

CONF = sys.argv[1]


def main():
    text = open(CONF).read()
    servers = re.findall(r"^\s*server\s+icedem-\d+:8080\s+([^;]*);", text, re.M)
    assert len(servers) == 3, f"{len(servers)} upstream servers, not 3"
    for params in servers:
        assert re.search(r"\bmax_fails=[1-9]", params), f"no max_fails in '{params}'"
        assert re.search(r"\bfail_timeout=\d+s", params), f"no fail_timeout in '{params}'"
    nexts = re.findall(r"^\s*proxy_next_upstream\s+([^;]*);", text, re.M)
    assert nexts, "no proxy_next_upstream"
    for n in nexts:
        words = n.split()
        assert "non_idempotent" not in words, "POSTs would be resent to another server"
        assert "http_503" not in words, "a store outage would mark every server down (502)"
        assert "error" in words and "timeout" in words, n
    assert re.search(r"location /v1/ \{[^}]*proxy_pass http://icedem;", text), "no /v1/ proxy"

    nginx = nginx_binary()
    if nginx is None:
        print("SKIP: nginx is not installed (scripts/setup.sh --test installs it)")
        return 77
    with tempfile.TemporaryDirectory(prefix="icedem-nginx-t-") as prefix:
        conf = os.path.join(prefix, "nginx.conf")
        with open(conf, "w") as f:
            f.write(render(text, 18080, [18081, 18082, 18083], prefix))
        r = subprocess.run([nginx, "-t", "-p", prefix + "/", "-c", conf,
                            "-g", "error_log stderr notice;"],
                           capture_output=True, text=True, timeout=30)
        out = r.stdout + r.stderr
        assert r.returncode == 0 and "test is successful" in out, out
    # A broken config must fail the same check (the check can fail).
    with tempfile.TemporaryDirectory(prefix="icedem-nginx-t-") as prefix:
        conf = os.path.join(prefix, "nginx.conf")
        with open(conf, "w") as f:
            f.write(render(text, 18080, [18081, 18082, 18083], prefix)
                    .replace("proxy_next_upstream error timeout;", "proxy_next_upstream sometimes;"))
        r = subprocess.run([nginx, "-t", "-p", prefix + "/", "-c", conf],
                           capture_output=True, text=True, timeout=30)
        assert r.returncode != 0, "nginx -t accepted an invalid proxy_next_upstream"
    print("PASS: nginx -t accepts deploy/nginx/icedem.conf; upstream and retry rules as promised")
    return 0


if __name__ == "__main__":
    sys.exit(main())
