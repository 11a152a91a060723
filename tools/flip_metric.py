#!/usr/bin/env python3
"""Mean HDR-FLIP of an image against a reference, for `tessera render --reference`.

Standard input: a line "W H", then W*H*3 float32 RGB values of the reference,
then as many of the image (linear, row-major from the top). Prints one JSON
line: {"flip": mean, "tool": ...} or {"error": why} (exit 3 when a module is
missing). Uses NVIDIA's maintained FLIP (PyPI `flip-evaluator`); install it
with `tools/bootstrap.sh flip` (a .venv beside the sources).
"""
import json
import sys


def main():
    try:
        import numpy as np
        import flip_evaluator
    except ImportError as e:
        print(json.dumps({"error": f"{e.name} is not installed (tools/bootstrap.sh flip installs flip-evaluator)"}))
        return 3
    data = sys.stdin.buffer.read()
    header, _, body = data.partition(b"\n")
    w, h = (int(v) for v in header.split())
    n = w * h * 3
    pixels = np.frombuffer(body, dtype=np.float32)
    if pixels.size != 2 * n:
        print(json.dumps({"error": f"expected {2 * n} floats, got {pixels.size}"}))
        return 2
    ref = np.clip(pixels[:n].reshape(h, w, 3), 0.0, None)
    img = np.clip(pixels[n:].reshape(h, w, 3), 0.0, None)
    _, mean, _ = flip_evaluator.evaluate(ref, img, "HDR", applyMagma=False)
    try:
        from importlib.metadata import version
        tool = f"flip-evaluator {version('flip-evaluator')}"
    except Exception:
        tool = "flip-evaluator"
    print(json.dumps({"flip": float(mean), "tool": tool}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
