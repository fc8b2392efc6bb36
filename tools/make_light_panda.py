"""Write urdf/franka_panda/: the Franka Panda of pybullet_data with lighter visual meshes.

The overhead camera (PyBullet's TinyRenderer) pays for every triangle it is given, and the
Panda's visual meshes are 101,000 triangles, half of a tabletop frame's render time
(README, Speed). The scene needs the arm's silhouette, not its fillets: each visual mesh is
simplified by vertex clustering (vertices merged per CELL-metre grid cell, two pixels of the
overhead frame at the table, four of the close-up; faces that collapse dropped: 101,735 ->
9,831 triangles, a few pin-holes in the shell's shaded side), separately for each colour
of its texture, so the white shell, the grey joints and the status lights keep their
colours. The URDF, the collision meshes and the texture are copied unchanged, so the
physics is the same; `testbed.tasks.loader.resolve_model` finds the project's copy before
pybullet_data's, so every task naming `franka_panda/panda.urdf` loads it.

    python tools/make_light_panda.py [--cell 0.012]

The files it writes are committed (Apache-2.0, as the original: LICENSE.txt is copied).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np
import pybullet_data
import trimesh
from PIL import Image

OUT = Path(__file__).resolve().parent.parent / "urdf" / "franka_panda"
CELL = 0.012  # metres
COLOUR_STEP = 32  # texture colours are told apart at this step (of 255)


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray, list[tuple[str, np.ndarray, np.ndarray]]]:
    """(vertices, texture coordinates, [(material, faces' vertex indices, faces' uv indices)])
    of an OBJ file, polygons fanned into triangles, grouped by `usemtl`."""
    verts, uvs, groups = [], [], {}
    material = ""
    for line in path.read_text().splitlines():
        head, _, rest = line.partition(" ")
        if head == "v":
            verts.append([float(x) for x in rest.split()[:3]])
        elif head == "vt":
            uvs.append([float(x) for x in rest.split()[:2]])
        elif head == "usemtl":
            material = rest.strip()
        elif head == "f":
            corners = [c.split("/") for c in rest.split()]
            v = [int(c[0]) - 1 for c in corners]
            t = [int(c[1]) - 1 if len(c) > 1 and c[1] else 0 for c in corners]
            faces, tex = groups.setdefault(material, ([], []))
            for k in range(1, len(v) - 1):
                faces.append([v[0], v[k], v[k + 1]])
                tex.append([t[0], t[k], t[k + 1]])
    return (np.array(verts), np.array(uvs) if uvs else np.zeros((1, 2)),
            [(m, np.array(f), np.array(t)) for m, (f, t) in groups.items()])


def _texture_keys(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """The texture's colour (quantised) at each face's UV centre."""
    h, w = image.shape[:2]
    rows = np.clip(((1.0 - uv[:, 1]) * h).astype(int), 0, h - 1)
    cols = np.clip((uv[:, 0] * w).astype(int), 0, w - 1)
    return image[rows, cols] // COLOUR_STEP


def cluster(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertex clustering: one vertex (the mean) per occupied grid cell; faces that lose a
    corner to a merge are dropped, and so are repeats."""
    keys = np.floor(vertices / cell).astype(np.int64)
    _, ids, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    ids = ids.ravel()
    merged = np.zeros((len(counts), 3))
    np.add.at(merged, ids, vertices)
    merged /= counts[:, None]
    new = ids[faces]
    keep = (new[:, 0] != new[:, 1]) & (new[:, 1] != new[:, 2]) & (new[:, 0] != new[:, 2])
    new = new[keep]
    _, first = np.unique(np.sort(new, axis=1), axis=0, return_index=True)
    return merged, new[np.sort(first)]


def simplify(source: Path, target: Path, image: np.ndarray, cell: float) -> tuple[int, int]:
    """Write the simplified OBJ, part by part (a material, and a colour of the texture
    within it); (triangles before, after)."""
    vertices, uvs, groups = read_obj(source)
    lines = [f"# {source.name} of pybullet_data's Franka Panda, simplified by tools/make_light_panda.py "
             f"(vertex clustering, {cell * 1000:g} mm cells, per material and texture colour)",
             f"mtllib {source.stem}.mtl"]
    offset, parts, before, after = 0, 0, 0, 0
    for material, faces, tex in groups:
        before += len(faces)
        centres = uvs[tex].mean(axis=1)
        keys = _texture_keys(image, centres)
        for key in np.unique(keys, axis=0):
            picked = np.all(keys == key, axis=1)
            verts, kept = cluster(vertices, faces[picked], cell)
            if not len(kept):
                continue
            used = np.unique(kept)
            remap = np.full(len(verts), -1)
            remap[used] = np.arange(len(used))
            verts, kept = verts[used], remap[kept]
            normals = trimesh.Trimesh(verts, kept, process=False).vertex_normals
            parts += 1
            u, v = centres[picked][0]  # a point of this colour in the texture, for the whole part
            lines += [f"usemtl {material}", f"vt {u:.6f} {v:.6f}"]
            lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in verts]
            lines += [f"vn {x:.5f} {y:.5f} {z:.5f}" for x, y, z in normals]
            lines += [" ".join(["f"] + [f"{offset + i + 1}/{parts}/{offset + i + 1}" for i in face]) for face in kept]
            offset += len(verts)
            after += len(kept)
    target.write_text("\n".join(lines) + "\n")
    return before, after


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell", type=float, default=CELL, help="grid cell, metres")
    args = parser.parse_args()
    source = Path(pybullet_data.getDataPath()) / "franka_panda"
    if OUT.exists():
        shutil.rmtree(OUT)
    (OUT / "meshes" / "visual").mkdir(parents=True)
    shutil.copytree(source / "meshes" / "collision", OUT / "meshes" / "collision")
    shutil.copy(source / "LICENSE.txt", OUT / "LICENSE.txt")
    urdf = (source / "panda.urdf").read_text()
    note = ("<!-- pybullet_data's franka_panda/panda.urdf, its visual meshes simplified for the overhead camera "
            "by tools/make_light_panda.py; everything else as the original. -->\n")
    (OUT / "panda.urdf").write_text(urdf.replace("<robot ", note + "<robot ", 1))
    visual = source / "meshes" / "visual"
    for extra in visual.iterdir():
        if extra.suffix in (".mtl", ".png"):
            shutil.copy(extra, OUT / "meshes" / "visual" / extra.name)
    image = np.asarray(Image.open(visual / "colors.png").convert("RGB"))
    before = after = 0
    for obj in sorted(visual.glob("*.obj")):
        b, a = simplify(obj, OUT / "meshes" / "visual" / obj.name, image, args.cell)
        before, after = before + b, after + a
        print(f"{obj.name}: {b} -> {a} triangles")
    print(f"visual meshes: {before} -> {after} triangles")


if __name__ == "__main__":
    main()
