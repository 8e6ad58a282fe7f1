#!/usr/bin/env python3
"""The deployment files of deploy/ read back: every YAML file parses (Debian's
python3-yaml), the Kubernetes manifests have what a cluster needs and what
deploy/README.md promises (kind and apiVersion, three replicas, readiness on
/v1/health/ready and liveness on /v1/health/live, requests and limits, the database
URL from a Secret, a PodDisruptionBudget and a Service whose selectors pick the
Deployment's pods), the compose file has PostgreSQL, three icedem servers on it and
nginx, and the Dockerfile is multi-stage on Debian 12, runs as a non-root user and
checks /v1/health/live. No container engine or cluster is needed (none is here).
Skipped (exit 77) without the yaml module.

usage: manifests_test.py PATH/TO/deploy
"""
import glob
import os
import re
import sys

DEPLOY = sys.argv[1]
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)


def dig(doc, *keys):
    for k in keys:
        if isinstance(doc, dict):
            doc = doc.get(k)
        elif isinstance(doc, list) and isinstance(k, int) and k < len(doc):
            doc = doc[k]
        else:
            return None
    return doc


def check_k8s(docs_by_file):
    docs = [(f, d) for f, ds in docs_by_file.items() for d in ds if d is not None]
    for f, d in docs:
        if dig(d, "kind") == "Kustomization":
            for res in d.get("resources", []):
                check(os.path.exists(os.path.join(os.path.dirname(f), res)),
                      f"{f}: resource {res} does not exist")
            continue
        for key in ("apiVersion", "kind"):
            check(isinstance(d.get(key), str) and d[key], f"{f}: no {key}")
        check(dig(d, "metadata", "name"), f"{f}: {d.get('kind')} without metadata.name")
    kinds = {}
    for f, d in docs:
        kinds.setdefault(d.get("kind"), []).append(d)
    deployments = kinds.get("Deployment", [])
    check(len(deployments) == 1, f"{len(deployments)} Deployments, not 1")
    if not deployments:
        return
    dep = deployments[0]
    check(dep["apiVersion"] == "apps/v1", "Deployment not apps/v1")
    check(dig(dep, "spec", "replicas") == 3, "Deployment replicas is not 3")
    pod_labels = dig(dep, "spec", "template", "metadata", "labels") or {}
    selector = dig(dep, "spec", "selector", "matchLabels") or {}
    check(selector and all(pod_labels.get(k) == v for k, v in selector.items()),
          "the Deployment's selector does not match its pods' labels")
    check(dig(dep, "spec", "template", "spec", "securityContext", "runAsNonRoot") is True,
          "pods may run as root")
    containers = dig(dep, "spec", "template", "spec", "containers") or []
    check(len(containers) == 1, "not one container")
    for c in containers:
        name = c.get("name")
        ports = {p.get("name"): p.get("containerPort") for p in c.get("ports", [])}
        for probe, path in (("readinessProbe", "/v1/health/ready"),
                            ("livenessProbe", "/v1/health/live")):
            get = dig(c, probe, "httpGet") or {}
            check(get.get("path") == path, f"{name}: {probe} is not GET {path}")
            port = get.get("port")
            check(port in ports or port in ports.values(), f"{name}: {probe} port {port} unknown")
        for kind in ("requests", "limits"):
            for res in ("cpu", "memory"):
                check(dig(c, "resources", kind, res) is not None, f"{name}: no {kind}.{res}")
        env = {e.get("name"): e for e in c.get("env", [])}
        refs = [e for e in env.values() if dig(e, "valueFrom", "secretKeyRef", "name")]
        check(refs, f"{name}: no env from a secretKeyRef")
        args = [str(a) for a in c.get("args", [])]
        # The store's URL comes from the Secret as ICEDEM_STORE (read by icedem itself),
        # never as an argument (it would show in the process list).
        check(dig(env.get("ICEDEM_STORE", {}), "valueFrom", "secretKeyRef", "name"),
              f"{name}: ICEDEM_STORE is not taken from a secretKeyRef")
        check("--store" not in args and "--db" not in args,
              f"{name}: a store argument would override ICEDEM_STORE")
        check(not any("postgresql://" in a for a in args), f"{name}: a database URL in args")
        for mount in c.get("volumeMounts", []):
            vols = {v["name"] for v in dig(dep, "spec", "template", "spec", "volumes") or []}
            check(mount["name"] in vols, f"{name}: mount {mount['name']} has no volume")
    secret_names = {dig(d, "metadata", "name") for d in kinds.get("Secret", [])}
    for c in containers:
        for e in c.get("env", []):
            ref = dig(e, "valueFrom", "secretKeyRef")
            if ref:
                check(ref.get("name") in secret_names,
                      f"secretKeyRef {ref.get('name')} is not in the example Secrets")
    for kind, api in (("Service", "v1"), ("PodDisruptionBudget", "policy/v1")):
        objs = kinds.get(kind, [])
        check(len(objs) == 1, f"{len(objs)} {kind}s, not 1")
        for o in objs:
            check(o["apiVersion"] == api, f"{kind} apiVersion {o['apiVersion']}, not {api}")
            sel = dig(o, "spec", "selector")
            sel = sel.get("matchLabels", sel) if isinstance(sel, dict) else {}
            check(sel and all(pod_labels.get(k) == v for k, v in sel.items()),
                  f"the {kind}'s selector does not pick the Deployment's pods")
    for pdb in kinds.get("PodDisruptionBudget", []):
        n = dig(pdb, "spec", "minAvailable")
        check(isinstance(n, int) and 1 <= n < 3, f"PDB minAvailable {n}: drains blocked or no budget")
    for svc in kinds.get("Service", []):
        for p in dig(svc, "spec", "ports") or []:
            target = p.get("targetPort")
            check(any(target in (n, v) for c in containers
                      for n, v in ((q.get("name"), q.get("containerPort"))
                                   for q in c.get("ports", []))),
                  f"Service targetPort {target} is no container port")


def check_compose(doc):
    services = doc.get("services", {})
    check("postgres" in services, "compose: no postgres service")
    check("nginx" in services, "compose: no nginx service")
    icedems = [n for n in services if n.startswith("icedem-")]
    check(len(icedems) == 3, f"compose: {len(icedems)} icedem servers, not 3")
    for n in icedems:
        cmd = services[n].get("command", [])
        store = str((services[n].get("environment") or {}).get("ICEDEM_STORE", ""))
        check(store.startswith("postgresql://") and "--store" not in cmd and "--db" not in cmd,
              f"compose: {n} has no ICEDEM_STORE postgresql:// (and no store argument)")
        check("--server-id" in cmd and cmd[cmd.index("--server-id") + 1] == n,
              f"compose: {n}'s --server-id is not its name")
        check(services[n].get("image") or services[n].get("build"), f"compose: {n} no image")
    vols = services.get("nginx", {}).get("volumes", [])
    check(any(str(v).startswith("./nginx/icedem.conf:") for v in vols),
          "compose: nginx does not mount deploy/nginx/icedem.conf")
    conf = open(os.path.join(DEPLOY, "nginx", "icedem.conf")).read()
    for n in icedems:
        check(re.search(rf"server\s+{n}:8080\b", conf), f"nginx upstream lacks {n}:8080")


def check_dockerfile(text):
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    froms = [ln for ln in lines if ln.upper().startswith("FROM ")]
    check(len(froms) >= 2, "Dockerfile: not multi-stage")
    check(all(re.match(r"FROM debian:12(-slim)?\b", f) for f in froms),
          f"Dockerfile: not Debian 12 everywhere: {froms}")
    users = [ln.split()[1] for ln in lines if ln.upper().startswith("USER ")]
    check(users and users[-1].split(":")[0] not in ("0", "root"), "Dockerfile: runs as root")
    check(any(ln.upper().startswith("HEALTHCHECK") for ln in lines), "Dockerfile: no HEALTHCHECK")
    check("/v1/health/live" in text, "Dockerfile: the healthcheck is not /v1/health/live")


def main():
    try:
        import yaml
    except ImportError:
        print("SKIP: python3 has no yaml module (Debian's python3-yaml, scripts/setup.sh --test)")
        return 77
    files = sorted(glob.glob(os.path.join(DEPLOY, "**", "*.y*ml"), recursive=True))
    check(len(files) >= 5, f"only {len(files)} YAML files under {DEPLOY}")
    parsed = {}
    for f in files:
        try:
            with open(f) as fh:
                parsed[f] = list(yaml.safe_load_all(fh))
        except yaml.YAMLError as e:
            failures.append(f"{f}: {e}")
    k8s = {f: d for f, d in parsed.items() if os.sep + "k8s" + os.sep in f}
    check(k8s, "no deploy/k8s manifests")
    check_k8s(k8s)
    compose = parsed.get(os.path.join(DEPLOY, "compose.yaml"))
    check(compose, "no deploy/compose.yaml")
    if compose:
        check_compose(compose[0])
    check_dockerfile(open(os.path.join(DEPLOY, "Dockerfile")).read())
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
        return 1
    print(f"PASS: {len(files)} YAML files parse; k8s, compose and Dockerfile as promised")
    return 0


if __name__ == "__main__":
    sys.exit(main())
