"""deploy/nginx/icedem.conf made runnable here: the compose service names and ports
replaced by loopback ports, and the paths (pid, temporary files) moved into a
temporary prefix, so that Debian's nginx runs it unprivileged and beside others.

    from nginx_config import render, nginx_binary
    text = render(open(conf).read(), listen_port, [p1, p2, p3], prefix)
"""
import os
import re
import shutil

UPSTREAM = re.compile(r"^(\s*server\s+)icedem-(\d+):8080(\b.*)$", re.M)


def nginx_binary():
    """Debian's nginx (scripts/setup.sh --test), or None."""
    for path in ("/usr/sbin/nginx", shutil.which("nginx")):
        if path and os.access(path, os.X_OK):
            return path
    return None


def render(text, listen_port, upstream_ports, prefix):
    """The config with its three upstream servers on 127.0.0.1:upstream_ports[k], its
    listen on 127.0.0.1:listen_port and every path under `prefix`."""
    servers = UPSTREAM.findall(text)
    assert [int(n) for _, n, _ in servers] == list(range(1, len(upstream_ports) + 1)), \
        f"the upstream lists {servers}, not icedem-1..{len(upstream_ports)}"

    def upstream(m):
        return f"{m.group(1)}127.0.0.1:{upstream_ports[int(m.group(2)) - 1]}{m.group(3)}"

    text = UPSTREAM.sub(upstream, text)
    text, n = re.subn(r"^(\s*)listen 8080;", rf"\g<1>listen 127.0.0.1:{listen_port};", text,
                      flags=re.M)
    assert n == 1, "no 'listen 8080;' line"
    text, n = re.subn(r"^pid \S+;", f"pid {prefix}/nginx.pid;", text, flags=re.M)
    assert n == 1, "no pid line"
    text, n = re.subn(r"(_temp_path )/tmp/", rf"\g<1>{prefix}/", text)
    assert n == 5, f"{n} temp paths, not 5"
    text = text.replace("access_log /dev/stdout;", f"access_log {prefix}/access.log;")
    return text
