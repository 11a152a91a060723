#!/usr/bin/env python3
"""Seed inputs for the fuzz targets (tests/fuzz/), made from the bundled
scenes: every .gltf with its buffers and images packed in as data: URIs (the
in-memory loader reads no file), every .glb as it is, each of those as a
render request body, and HTTP requests carrying such bodies.

    tools/fuzz_seeds.py OUT_DIR     writes OUT_DIR/{gltf,request,http}/
"""
import base64
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MAX_SEED = 1 << 20  # the fuzz runs' -max_len
MAX_RENDERED_SEED = 64 << 10


def packed_gltf(path):
    doc = json.loads(path.read_text())
    for key in ("buffers", "images"):
        for item in doc.get(key, []):
            uri = item.get("uri")
            if not uri or uri.startswith("data:"):
                continue
            f = (path.parent / uri).resolve()
            if not f.is_file() or path.parent.resolve() not in f.parents:
                continue
            kind = "image/png" if f.suffix == ".png" else "image/jpeg" if f.suffix in (".jpg", ".jpeg") else "application/octet-stream"
            item["uri"] = "data:%s;base64,%s" % (kind, base64.b64encode(f.read_bytes()).decode())
    return json.dumps(doc, separators=(",", ":")).encode()


def http_post(path, body):
    return (b"POST %s HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: %d\r\n\r\n"
            % (path.encode(), len(body))) + body


def main():
    out = pathlib.Path(sys.argv[1])
    for sub in ("gltf", "request", "http"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    scenes = sorted(ROOT.glob("scenes/**/*.gltf")) + sorted(ROOT.glob("scenes/**/*.glb"))
    config = {"width": 8, "height": 8, "spp": 1, "max_depth": 3}
    for i, path in enumerate(scenes):
        data = packed_gltf(path) if path.suffix == ".gltf" else path.read_bytes()
        if len(data) > MAX_SEED:
            continue
        (out / "gltf" / ("%02d-%s" % (i, path.name))).write_bytes(data)
        spec = {"gltf": json.loads(data)} if path.suffix == ".gltf" else {"glb_base64": base64.b64encode(data).decode()}
        body = json.dumps({"scene": spec, "config": config}, separators=(",", ":")).encode()
        if len(body) <= MAX_SEED:
            (out / "request" / ("%02d-%s.json" % (i, path.stem))).write_bytes(body)
        # The HTTP target renders what it is sent: large models would take
        # seconds per input under the sanitizers (their BVH build), so only
        # the small ones seed it.
        if len(body) <= MAX_RENDERED_SEED:
            (out / "http" / ("%02d-%s.http" % (i, path.stem))).write_bytes(http_post("/v1/render", body))
    named = json.dumps({"scene": {"name": "triangle"}, "config": config}).encode()  # tests/fuzz/scenes/
    (out / "request" / "named.json").write_bytes(named)
    (out / "http" / "named-jobs.http").write_bytes(http_post("/v1/jobs", named) + b"GET /v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n")


if __name__ == "__main__":
    main()
