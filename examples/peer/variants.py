#!/usr/bin/env python3
"""Writes the rough and ten-rover variants of examples/peer/type_e_like_flat.toml into a folder,
matching the MuJoCo peer's `speed.py` variants (../shared/peers/mujoco):

  rough  the same rover on the peer's rough heightfield (256 x 256 over 16 m x 16 m, the heights
         of its `rover_mjcf.make_terrain`, written as an ESRI ASCII grid DEM), starting at
         x = -1.5 m, 1 mm above the highest terrain point, as the peer does;
  ten    ten rovers on flat ground at the peer's `grid_positions(10, 3.0)`.

Usage: variants.py FLAT_TOML PEER_DIR OUT_DIR   (needs numpy: run it with the peer's venv)
"""
import os
import re
import sys

flat_path, peer_dir, out_dir = sys.argv[1:4]
sys.path.insert(0, peer_dir)
import rover_mjcf as rm  # noqa: E402

flat = open(flat_path).read()
split = flat.index("[[bodies]]")
head, rover = flat[:split], flat[split:]
clearance_m = 0.001


def place(text, x, y, z):
    """The rover's free joint starts with its origin at (x, y, z)."""
    return text.replace('child = "chassis"\n', f'child = "chassis"\np0_m = [{x!r}, {y!r}, {z!r}]\n', 1)


# rough: the DEM, north row first, cell centres from -8 to 8 m.
h = rm.make_terrain()
n = h.shape[0]
half = 8.0
cell = 2 * half / (n - 1)
asc = os.path.join(out_dir, "peer_rough.asc")
with open(asc, "w") as f:
    f.write(f"ncols {n}\nnrows {n}\nxllcenter {-half!r}\nyllcenter {-half!r}\ncellsize {cell!r}\n")
    for row in h[::-1]:
        f.write(" ".join(f"{v:.9g}" for v in row) + "\n")
dem = f'[contact.terrain]\nkind = "dem"\nformat = "ascii_grid"\npath = "{asc}"\n'
rough_head = re.sub(r'\[contact\.terrain\]\nkind = "plane"\nheight_m = 0\.0\n', dem, head)
assert rough_head != head, "the flat file's terrain table was not found"
z0 = float(h.max()) + clearance_m
open(os.path.join(out_dir, "type_e_like_rough.toml"), "w").write(
    rough_head + place(rover, -1.5, 0.0, z0))

# ten: the rover's names prefixed r<i>_ (bodies, joints, servos and the references to them).
names = set(re.findall(r'^name = "([^"]+)"', rover, flags=re.M))
ref = re.compile(r'^(name|parent|child|body|joint) = "([^"]+)"', flags=re.M)
parts = []
for i, (x, y) in enumerate(rm.grid_positions(10, 3.0)):
    one = ref.sub(lambda m: f'{m.group(1)} = "r{i}_{m.group(2)}"' if m.group(2) in names
                  else m.group(0), rover)
    one = one.replace('child = "r%d_chassis"\n' % i, 'child = "r%d_chassis"\np0_m = [%r, %r, 0.0]\n' % (i, x, y), 1)
    parts.append(one)
open(os.path.join(out_dir, "type_e_like_ten.toml"), "w").write(head + "\n".join(parts))
