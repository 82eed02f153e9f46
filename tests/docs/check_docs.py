#!/usr/bin/env python3
"""The documentation says what the code does: every code excerpt that names an example file
is that file's text, and every relative link of README.md and docs/*.md reaches a file.

  check_docs.py SOURCE_DIR
"""
import os
import re
import sys

# (page, example, first line, last line): the page's excerpt from first to last line must be
# the example's lines from first to last, verbatim.
EXCERPTS = [
    ("README.md", "examples/quickstart.cpp", "#include <cstdio>", "}"),
    ("docs/design.md", "examples/custom_smoother.cpp", "template <class Scalar, class Index>",
     "    using smoother = sor<Scalar, Index>;"),
    ("docs/tutorial.md", "examples/error_estimate.cpp", "    std::vector<scene::sensor_values<double, 2>> sensors;",
     "    const auto rre = scene::richardson_extrapolate(sensors, prm);"),
    ("docs/tutorial.md", "examples/sph_code_particles.cpp", "    sph::particle_set<double> particles(x, y, wall, coarse);",
     "    particles.set_smoothing_lengths(h);"),
    ("docs/tutorial.md", "examples/moving_heat.cpp", "    transient::heat_stepper_params prm;",
     "        sph::make_uniform_lattice<double>(48), scene, {}, prm, vortex);"),
]


def excerpt(lines, first, last, where):
    try:
        i = lines.index(first)
    except ValueError:
        sys.exit(f"check_docs.py: {where} has no line '{first}'")
    for j in range(i, len(lines)):
        if lines[j] == last and j > i:
            return lines[i:j + 1]
    sys.exit(f"check_docs.py: {where} has no line '{last}' after '{first}'")


def main():
    root = sys.argv[1]
    failures = []
    for page, example, first, last in EXCERPTS:
        doc = open(os.path.join(root, page), encoding="utf-8").read().splitlines()
        src = open(os.path.join(root, example), encoding="utf-8").read().splitlines()
        if excerpt(doc, first, last, page) != excerpt(src, first, last, example):
            failures.append(f"{page}: the excerpt from '{first}' differs from {example}")
    pages = ["README.md"] + sorted("docs/" + f for f in os.listdir(os.path.join(root, "docs")) if f.endswith(".md"))
    for page in pages:
        text = open(os.path.join(root, page), encoding="utf-8").read()
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text):
            if re.match(r"^[a-z]+://", target):
                continue
            path = os.path.normpath(os.path.join(root, os.path.dirname(page), target))
            if not os.path.exists(path):
                failures.append(f"{page}: link to {target}, which does not exist")
    for f in failures:
        print(f)
    if failures:
        sys.exit(1)
    print(f"check_docs.py: {len(EXCERPTS)} excerpts and the links of {len(pages)} pages checked")


if __name__ == "__main__":
    main()
