#!/usr/bin/env bash
# Renders screenshots/real-model.png, screenshots/real-interior.png and
# screenshots/sponza-environments.png: two real, public glTF 2.0
# assets through `lookdev render` at 1280x720 with the asset-review look (presets/asset-review.look.ron: brighter ambient, a high sun, no DoF), to show that
# textured PBR files (base colour, metallic-roughness, normal, occlusion, emissive maps, alpha
# MASK foliage) render right. The models are NOT in this repository and this script does not
# download them (CI has no internet): fetch them once, then point the script at the folders.
# sponza-environments.png is Sponza under the flat ambient, the synthetic studio HDRI
# (`lookdev hdri studio`) and the procedural sky, side by side (needs imagemagick's convert).
#
#   usage: bash scripts/real-assets.sh WATERBOTTLE_DIR SPONZA_DIR   (either may be -: not rendered)
#      or: WATERBOTTLE_DIR=... SPONZA_DIR=... bash scripts/real-assets.sh
#   optional environment:
#     OUT_DIR=dir     where the two PNGs go (default: screenshots/)
#     VIEWS_DIR=dir   also write the albedo, normals, occlusion and emissive views of both shots
#     BENCH=1         also run `lookdev bench` on both shots (load/upload time, textures, MiB, pass times)
#     LOOKDEV=path    a lookdev binary to use (default: build and use target/release/lookdev)
#   needs: mesa-vulkan-drivers (lavapipe) without a GPU; python3 for the Sponza part merge (below)
#
# ---------------------------------------------------------------------------------------------
# Credits and licences (the models are third-party work; only our renders are committed)
#
# real-model.png: "Water Bottle", by Patrick Ryan / Microsoft. Public domain, CC0 1.0 Universal
#   (https://creativecommons.org/publicdomain/zero/1.0/), as published in Khronos'
#   glTF-Sample-Assets (Models/WaterBottle: "(c) 2018, Public. CC0 - Microsoft for Everything").
#   Copy used: https://github.com/PatrickRyanMS/SampleModels (the author's own sample repository),
#   folder WaterBottle/glTF/ at commit 80564628eb6efd668a6899e3fe68e072528d7945:
#   PF_WaterBottle_MR.gltf, PF_WaterBottle_MR.bin and four 2048x2048 PNGs (_baseColor,
#   _occlusionRoughnessMetallic, _normal, _emissive). That repository has no licence file of its
#   own; the licence above is Khronos' statement for the same model.
#   WATERBOTTLE_DIR is the folder holding PF_WaterBottle_MR.gltf (Khronos' copy, WaterBottle.gltf,
#   is accepted too, but the camera below was framed on the PF_ file).
#
# real-interior.png: "Crytek Sponza" (the Atrium Sponza Palace, Dubrovnik), modelled by Frank
#   Meinl at Crytek (2010) after Marko Dabrovic's original Sponza (2002); PBR textures by
#   Alexandre Pestana; glTF 2.0 conversion (tangents, PBR packing) from Khronos'
#   glTF-Sample-Models 2.0/Sponza. Usually credited as CC BY 3.0 (Frank Meinl, Crytek); note that
#   Khronos' glTF-Sample-Assets metadata for Models/Sponza lists the licence as
#   "LicenseRef-CRYENGINE-Agreement" (https://www.cryengine.com/ce-terms): check before
#   redistributing anything but a rendered picture with this credit.
#   Copy used: https://github.com/mavens-lab/webxr_latency at commit
#   898ace6c (files at the repository root): the same Khronos Sponza, split by that repository's
#   VIA.py into Sponza0.gltf .. Sponza102.gltf (one primitive each, with its own .bin) plus the
#   69 hash-named .jpg/.png textures. Its white.png is not in that repository; any white PNG works
#   (we took the 4x4 one from https://github.com/gnikoloff/webgpu-sponza-demo,
#   src/assets/sponza/white.png), and the merge below makes one when it is missing.
#   SPONZA_DIR is the folder holding Sponza0.gltf .. Sponza102.gltf (or a complete Sponza.gltf
#   with its Sponza.bin, which is then used as is).
# ---------------------------------------------------------------------------------------------
set -euo pipefail
cd "$(dirname "$0")/.."
WATERBOTTLE_DIR=${1:-${WATERBOTTLE_DIR:-}}
SPONZA_DIR=${2:-${SPONZA_DIR:-}}
if [[ -z $WATERBOTTLE_DIR || -z $SPONZA_DIR || ($WATERBOTTLE_DIR == - && $SPONZA_DIR == -) ]]; then
  sed -n '2,19p' "$0" >&2
  exit 2
fi
OUT_DIR=${OUT_DIR:-screenshots}
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
if [[ -z ${LOOKDEV:-} ]]; then
  cargo build -q --release -p lookdev
  LOOKDEV=$PWD/target/release/lookdev
fi
mkdir -p "$OUT_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Git LFS pointers or truncated downloads instead of real files give wrong pictures, not errors.
check_real() { # file...
  local f
  for f in "$@"; do
    [[ -s $f ]] || { echo "real-assets.sh: missing $f" >&2; exit 1; }
    if head -c 64 "$f" | grep -q 'git-lfs'; then
      echo "real-assets.sh: $f is a Git LFS pointer, not the file (git lfs pull)" >&2; exit 1
    fi
  done
}

# --- the water bottle -------------------------------------------------------------------------
model_args=()
if [[ $WATERBOTTLE_DIR != - ]]; then
bottle=$WATERBOTTLE_DIR/PF_WaterBottle_MR.gltf
[[ -f $bottle ]] || bottle=$WATERBOTTLE_DIR/WaterBottle.gltf
check_real "$bottle" "${bottle%.gltf}.bin" "${bottle%.gltf}"_*.png
# A 3/4 view from the front left, the "CLIMB HIGHER" label facing the camera, the bottle filling
# the frame's height; the default sun comes from the right (azimuth 35 deg, elevation 50 deg).
model_args=(--scene "$bottle" --look presets/asset-review.look.ron --size 1280x720 --eye -0.40,0.30,1.00 --target 0,0,0 --fov 30)
fi

# --- Sponza -----------------------------------------------------------------------------------
interior_args=()
if [[ $SPONZA_DIR == - ]]; then
  :
elif [[ -f $SPONZA_DIR/Sponza.gltf && -s $SPONZA_DIR/Sponza.bin ]]; then
  check_real "$SPONZA_DIR/Sponza.bin"
  sponza=(--scene "$SPONZA_DIR/Sponza.gltf")
else
  mapfile -t parts < <(ls "$SPONZA_DIR"/Sponza[0-9]*.gltf 2>/dev/null | sort -V)
  [[ ${#parts[@]} -gt 0 ]] || { echo "real-assets.sh: no Sponza.gltf (with Sponza.bin) or Sponza0.gltf.. in $SPONZA_DIR" >&2; exit 1; }
  check_real "${parts[@]}" "${parts[@]/%.gltf/.bin}"
  if command -v python3 >/dev/null; then
    # Join the parts into one glTF: each part's .bin stays a buffer of its own (referenced
    # in place), identical images, samplers, textures and materials are shared, so each of the
    # 69 textures is decoded and uploaded once (103 --scene options would load 307 of them).
    python3 - "$tmp/Sponza.gltf" "${parts[@]}" <<'EOF'
import json, os, struct, sys, zlib
out_path, parts = sys.argv[1], sys.argv[2:]
out_dir = os.path.dirname(os.path.abspath(out_path))
out = {"asset": {"version": "2.0", "generator": "lookdev scripts/real-assets.sh (merged parts)"},
       "buffers": [], "bufferViews": [], "accessors": [], "images": [], "samplers": [], "textures": [],
       "materials": [], "meshes": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0}
seen = {k: {} for k in ("images", "samplers", "textures", "materials")}
def intern(kind, obj):
    key = json.dumps(obj, sort_keys=True)
    if key not in seen[kind]:
        seen[kind][key] = len(out[kind]); out[kind].append(obj)
    return seen[kind][key]
def white_png(path):  # 1x1 white RGB PNG, for the texture the split copy lacks
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(b"\x00\xff\xff\xff")) + chunk(b"IEND", b""))
def rel(base, uri):
    path = os.path.join(base, uri)
    if not os.path.exists(path):
        if os.path.basename(uri) != "white.png":
            sys.exit(f"real-assets.sh: {path} is missing")
        path = os.path.join(out_dir, "white.png")
        if not os.path.exists(path): white_png(path)
    return os.path.relpath(path, out_dir)
for part in parts:
    g, base = json.load(open(part)), os.path.dirname(os.path.abspath(part))
    b0, v0, a0 = len(out["buffers"]), len(out["bufferViews"]), len(out["accessors"])
    out["buffers"] += [dict(b, uri=rel(base, b["uri"])) for b in g["buffers"]]
    out["bufferViews"] += [dict(v, buffer=v["buffer"] + b0) for v in g["bufferViews"]]
    out["accessors"] += [dict(a, bufferView=a["bufferView"] + v0) for a in g["accessors"]]
    images = [intern("images", {"uri": rel(base, i["uri"])}) for i in g.get("images", [])]
    samplers = [intern("samplers", s) for s in g.get("samplers", [])]
    textures = []
    for t in g.get("textures", []):
        t = dict(t, source=images[t["source"]])
        if "sampler" in t: t["sampler"] = samplers[t["sampler"]]
        textures.append(intern("textures", t))
    materials = []
    for m in g.get("materials", []):
        m = json.loads(json.dumps(m)); pbr = m.get("pbrMetallicRoughness", {})
        for slot in (pbr, m):
            for k in ("baseColorTexture", "metallicRoughnessTexture", "normalTexture", "occlusionTexture", "emissiveTexture"):
                if k in slot: slot[k]["index"] = textures[slot[k]["index"]]
        materials.append(intern("materials", m))
    name, m0 = os.path.splitext(os.path.basename(part))[0], len(out["meshes"])
    for mesh in g["meshes"]:
        mesh = json.loads(json.dumps(mesh)); mesh.setdefault("name", name)
        for p in mesh["primitives"]:
            p["attributes"] = {k: v + a0 for k, v in p["attributes"].items()}
            if "indices" in p: p["indices"] += a0
            if "material" in p: p["material"] = materials[p["material"]]
        out["meshes"].append(mesh)
    for n in g["nodes"]:
        n = dict(n); n.setdefault("name", name)
        if "mesh" in n: n["mesh"] += m0
        out["scenes"][0]["nodes"].append(len(out["nodes"])); out["nodes"].append(n)
json.dump(out, open(out_path, "w"))
print(f"real-assets.sh: merged {len(parts)} parts: {len(out['materials'])} materials, {len(out['images'])} images", file=sys.stderr)
EOF
    sponza=(--scene "$tmp/Sponza.gltf")
  else
    echo "real-assets.sh: no python3: loading the ${#parts[@]} parts as repeated --scene (slow, duplicate textures)" >&2
    sponza=()
    for p in "${parts[@]}"; do sponza+=(--scene "$p"); done
  fi
fi
# Standing in the courtyard near its west end (1.8 m eye height), looking east along the atrium
# and a little up: the banners, hanging lamps and alpha-masked ivy on both arcades, the lion head
# at the far end, the sky slot and the sun-lit upper wall on the left.
if [[ $SPONZA_DIR != - ]]; then
  interior_view=("${sponza[@]}" --look presets/asset-review.look.ron --eye -8.5,1.8,0.6 --target 6,5.5,-1.5 --fov 62)
  interior_args=("${interior_view[@]}" --size 1280x720)
fi

if [[ ${#model_args[@]} -gt 0 ]]; then
  "$LOOKDEV" render "${model_args[@]}" --out "$OUT_DIR/real-model.png"
  echo "$OUT_DIR/real-model.png"
fi
if [[ ${#interior_args[@]} -gt 0 ]]; then
  "$LOOKDEV" render "${interior_args[@]}" --out "$OUT_DIR/real-interior.png"
  echo "$OUT_DIR/real-interior.png"
  # Image-based lighting: the same view under the flat ambient, the studio HDRI and the sky.
  if command -v convert >/dev/null; then
    "$LOOKDEV" hdri studio --out "$tmp/studio.hdr"
    for env in none "$tmp/studio.hdr" sky; do
      "$LOOKDEV" render "${interior_view[@]}" --size 512x288 --environment "$env" --out "$tmp/sponza-$(basename "$env" .hdr).png"
    done
    convert "$tmp"/sponza-none.png "$tmp"/sponza-studio.png "$tmp"/sponza-sky.png +append "$OUT_DIR/sponza-environments.png"
    echo "$OUT_DIR/sponza-environments.png"
  fi
fi

if [[ -n ${VIEWS_DIR:-} ]]; then
  mkdir -p "$VIEWS_DIR"
  for view in albedo normals occlusion emissive; do
    [[ ${#model_args[@]} -eq 0 ]] || "$LOOKDEV" render "${model_args[@]}" --view "$view" --out "$VIEWS_DIR/real-model-$view.png"
    [[ ${#interior_args[@]} -eq 0 ]] || "$LOOKDEV" render "${interior_args[@]}" --view "$view" --out "$VIEWS_DIR/real-interior-$view.png"
  done
  echo "$VIEWS_DIR/real-{model,interior}-{albedo,normals,occlusion,emissive}.png"
fi
if [[ -n ${BENCH:-} ]]; then
  [[ ${#model_args[@]} -eq 0 ]] || "$LOOKDEV" bench "${model_args[@]}" --frames 3
  [[ ${#interior_args[@]} -eq 0 ]] || "$LOOKDEV" bench "${interior_args[@]}" --frames 3
fi
