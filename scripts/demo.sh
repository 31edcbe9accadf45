#!/usr/bin/env bash
# The main job (README's first command): installs what is needed, builds terracast, fetches the
# real data, builds the tile stores and renders views of each into renders/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup.sh
bash scripts/fetch_data.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target terracast
TC=build/app/terracast
mkdir -p stores renders
store() {  # store SRC NAME [colour options, --color-name LAYER last]
  local src=$1 name=$2
  shift 2
  local layer=""
  [ $# -gt 0 ] && layer="stores/$name.tcs/color/${*: -1}.tcs"
  if [ ! -f "stores/$name.tcs/manifest.txt" ] || [ "stores/$name.tcs/manifest.txt" -ot "$src" ] ||
     { [ -n "$layer" ] && [ ! -f "$layer/manifest.txt" ]; }; then
    "$TC" build "$src" -o "stores/$name.tcs" --force "$@"
  fi
}
# Colour layers (issue 4), each at its own resolution: Blue Marble 4096x2048 on ETOPO5 4320x2161
# and Marble's 2700x1350 on its 10800x5400 relief, placed by extent; Landsat 7 (28.5 m, bands
# 3,2,1, contrast-stretched) on the 90 m Olinda DEM by its own georeference.
store data/etopo5.tif etopo5 --color data/earth-blue-marble.jpg --color-extent -180,-90,180,90 --color-name bluemarble
store data/marble_srtm3.tif marble --color data/marble_bluemarble.jpg --color-extent -180,-90,180,90 --color-name bluemarble
store data/N57E011.hgt srtm3
store data/olinda_dem_utm25s.tif olinda --color data/L7_ETMs.tif --color-bands 3,2,1 --color-stretch auto --color-name landsat
# A vector layer (issue 16): Natural Earth's 1:50M country borders and coastlines (npm world-atlas),
# drawn afresh at every level into an overlay of ETOPO5: above Blue Marble in its textured views.
[ -f stores/etopo5.tcs/color/borders.tcs/manifest.txt ] ||
  "$TC" build --vector data/countries-50m.json --vector-name borders --vector-style stroke=white,width=1px -o stores/etopo5.tcs
render() {  # render STORE NAME CAMERA [options...]
  local s=$1 n=$2 c=$3
  shift 3
  "$TC" render "stores/$s.tcs" --camera "$c" --size 1280x720 -o "renders/$n.png" "$@"
}
# ETOPO5 (5', land and sea floor). Heights exaggerated x20 where the view is oblique. A geographic
# store is on the globe (--earth auto); without a camera, render shows the overview (the globe).
"$TC" render stores/etopo5.tcs --size 1280x720 -o renders/etopo5_overview.png
render etopo5 etopo5_world_down       0,10,30000000,0,-90 --fov 60
render etopo5 etopo5_world_flat       0,10,30000000,0,-90 --fov 60 --earth flat  # the plate carree, for comparison
render etopo5 etopo5_globe            20,10,20000000,0,-90 --fov 60
render etopo5 etopo5_globe_europe     30,15,6000000,0,-60 --height-scale 20
render etopo5 etopo5_india_down       20,80,3500000,0,-90
render etopo5 etopo5_himalaya_oblique 18,86,900000,0,-22 --height-scale 20
render etopo5 etopo5_alps_oblique     40,9,500000,10,-25 --height-scale 20
render etopo5 etopo5_andes_oblique    -22,-90,600000,80,-18 --height-scale 20
render etopo5 etopo5_atlantic_ridge   10,-60,2500000,60,-35 --height-scale 30
# Marble SRTM30-derived relief (2').
render marble marble_himalaya_oblique 18,86,900000,0,-22 --height-scale 20
render marble marble_mediterranean    28,15,1800000,0,-40 --height-scale 20
# SRTM3 N57E011 (3", Gothenburg and the Kattegat coast).
render srtm3  srtm3_gothenburg        57.55,11.70,6000,30,-30 --height-scale 3
render srtm3  srtm3_down              57.5,11.5,90000,0,-90
# Olinda / Recife, Brazil (90 m, UTM 25S).
render olinda olinda_oblique          -8.07,-34.87,2500,0,-35 --height-scale 5
render olinda olinda_down             -7.995,-34.871,14000,0,-90
# Several stores on one globe (issue 12): SRTM3 and Olinda (UTM 25S) at their places inside ETOPO5;
# where the finer store covers the ground it wins, the global store shows everywhere else.
"$TC" render stores/etopo5.tcs stores/srtm3.tcs --camera 57.5,10.4,1500,80,-2 --size 1280x720 -o renders/stack_kattegat.png
"$TC" render stores/etopo5.tcs stores/srtm3.tcs --camera 57.6,11.2,40000,60,-40 --size 1280x720 -o renders/stack_gothenburg.png
"$TC" render stores/etopo5.tcs stores/olinda.tcs --camera -8.06,-34.93,12000,45,-40 --size 1280x720 -o renders/stack_olinda.png
# Exact mode and the pixel LOD rule for comparison with the paper's rule above.
render etopo5 etopo5_himalaya_exact   18,86,900000,0,-22 --height-scale 20 --lod exact
render etopo5 etopo5_himalaya_pixel   18,86,900000,0,-22 --height-scale 20 --lod pixel
# Textured, colour-mapped and split views (issue 4), a GMT colour table, and the LOD views.
render etopo5 etopo5_himalaya_textured 18,86,900000,0,-22 --height-scale 20 --mode textured
render etopo5 etopo5_himalaya_split    18,86,900000,0,-22 --height-scale 20 --mode split
render etopo5 etopo5_india_textured    20,80,3500000,0,-90 --mode textured
render etopo5 etopo5_india_split       20,80,3500000,0,-90 --mode split
render etopo5 etopo5_world_etopo1_cpt  0,10,30000000,0,-90 --fov 60 --colormap etopo1
render marble marble_mediterranean_textured 28,15,1800000,0,-40 --height-scale 20 --mode textured
render olinda olinda_textured          -8.07,-34.87,2500,0,-35 --height-scale 5 --mode textured
render olinda olinda_split             -8.07,-34.87,2500,0,-35 --height-scale 5 --mode split
render olinda olinda_down_textured     -7.995,-34.871,14000,0,-90 --mode textured
render olinda olinda_l_tex             -8.07,-34.87,2500,0,-35 --height-scale 5 --mode l_tex
render etopo5 etopo5_himalaya_l_opt    18,86,900000,0,-22 --height-scale 20 --mode l_opt
render etopo5 etopo5_himalaya_steps    18,86,900000,0,-22 --height-scale 20 --mode steps
render etopo5 etopo5_europe_borders     45,14,5000000,0,-85 --height-scale 20 --mode textured
# Map furniture (issue 16): the colour legend, a scale bar, the north arrow, the read-out in DMS and
# three placemarks (each drawn only where the ray cast sees its ground).
render srtm3  srtm3_gothenburg_furniture 57.55,11.70,6000,30,-30 --height-scale 3 --furniture all --coords dms \
  --placemark "57.7089,11.9746,Gothenburg" --placemark "57.6886,11.9005,Älvsborg Bridge" --placemark "57.6150,11.7900,Styrsö"
# A viewshed (issue 16): what an observer 30 m above Gothenburg's hills sees within 8 km, as a GeoTIFF.
"$TC" viewshed stores/srtm3.tcs --observer "57.70, 11.97" --observer-height 30 --radius 8000 -o renders/viewshed_gothenburg.tif
echo "renders written to $ROOT/renders/"
