// The commands and their own options (the render options come from the options model).
#include "app/cli/Commands.h"

#include "app/bench/BenchCommands.h"
#include "app/cli/CommandLine.h"
#include "app/cli/ParetoPlot.h"

namespace tc::cli {

namespace {

const char* kBuildFooter =
    "SRC: any single-band GDAL raster (GeoTIFF, NetCDF, SRTM .hgt, VRT, ...) in WGS 84 lon/lat or any projected CRS\n"
    "PROJ knows (kept in its own grid; --crs reprojects), several of them or a folder of tiles (one mosaic),\n"
    "or synthetic:fractal:WxH[:SEED] / synthetic:city:... / synthetic:global:... (SYNTHETIC test terrain).\n"
    "Without SRC, --color IMG adds a colour layer to the existing STORE (one per --color-name; render draws\n"
    "them all, coarsest at the bottom, or the stack --layers NAME[:OPACITY],... names).\n"
    "Example: terracast build data/etopo5.tif -o stores/etopo5.tcs --color data/earth-blue-marble.jpg \\\n"
    "           --color-extent -180,-90,180,90";

const char* kRenderFooter =
    "The camera: --camera LAT,LON,ALT,HEADING,PITCH[,ROLL] (degrees, metres above the data's datum; heading\n"
    "clockwise from true north, pitch negative looking down), or --goto POSITION (decimal, DMS, UTM/UPS or MGRS)\n"
    "seen from --range metres, or --from-json SHOT.json (a viewer screenshot's sidecar), or --flight F.csv.\n"
    "Without one: the overview (a global store: the whole globe from ~12,000 km; a regional one: all of it).\n"
    "Example: terracast render stores/etopo5.tcs --goto '27.99,86.93' --range 60000 --height-scale 3 -o everest.png";

const char* kViewFooter =
    "Keys: W/S/A/D fly, Q/E down/up, Shift x5, right drag look, left drag orbit, wheel zoom, G goto, O home,\n"
    "1-7 view modes, R refinement, V vsync, P screenshot (+ JSON sidecar), F record a flight, M measure (click the\n"
    "ground: a path's length along the geodesic and the ground; Backspace undo, Delete clear), H help, F1 HUD.\n"
    "Script commands (--script): goto POSITION [@ RANGE], flyto, home, camera, fly, zoom, orbit, set OPTION VALUE,\n"
    "get OPTION, mode, refine, lod, frames N, wait [MAXFRAMES], measure [PLACE|pick|undo|clear], screenshot PNG,\n"
    "windowshot PNG, hud on|off, help, record, play, quit.";

const std::vector<OptionDecl> kCameraOptions = {
    {"--camera", "LAT,LON,ALT,HEADING,PITCH[,ROLL]", "deg, m", "the overview", "the camera pose"},
    {"--goto", "POSITION", "", "", "put a place (decimal, DMS, UTM/UPS, MGRS) on the screen centre"},
    {"--range", "M", "m", "2000", "with --goto: distance from the place"},
    {"--heading", "DEG", "deg", "0", "with --goto: view heading, clockwise from true north"},
    {"--pitch", "DEG", "deg", "-45", "with --goto: view pitch (negative looks down)"},
};

std::vector<OptionDecl> concat(std::vector<OptionDecl> a, const std::vector<OptionDecl>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const char* programName() { return "terracast"; }
const char* programFooter() { return "Run 'terracast COMMAND --help' for a command's options."; }

const std::vector<CommandDecl>& commands() {
  bench::setPlotWriter(&writePlotPng);  // bench sweep --plot (terracast-device has no image writer)
  static const std::vector<CommandDecl> cmds = {
      {"build", "a DEM (or imagery) -> a max-pyramid tile store", "SRC",
       "the DEM: a GDAL raster, several tiles of one grid (files, a folder of .hgt or GeoTIFF tiles, a quoted "
       "glob: one mosaic), or a synthetic: spec (see below)",
       0, 4096,
       concat(buildHeightOptions(),
              {{"--band", "N", "", "the only band", "the raster band holding heights"},
               {"--z-factor", "F", "", "the file's height unit",
                "heights are multiplied by F (e.g. 0.3048 for feet); without it the band's or vertical CRS's unit is "
                "converted to metres"},
               {"--assign-crs", "CRS", "", "the raster's own",
                "the CRS the DEM is in (EPSG:CODE): for one without a CRS, or to override it"},
               {"--crs", "CRS", "", "the raster's own grid",
                "reproject the heights into this CRS (EPSG:CODE) with GDAL's warper, bilinear, band by band"},
               {"--color", "IMG", "", "", "drape this image as a colour layer"},
               {"--color-name", "NAME", "", "the image's file name", "colour layer name (letters, digits, - and _)"},
               {"--color-extent", "W,S,E,N", "CRS units", "the image's georeference",
                "place a plain image by its extent in the heights' CRS"},
               {"--color-bands", "R,G,B", "", "1,2,3", "bands of the image used as red, green, blue"},
               {"--color-stretch", "none|auto|LO/HI", "", "none", "contrast stretch (auto: each band's 2-98 % cut)"},
               {"--color-tile-size", "N", "texels", "512", "colour layer tile side"},
               {"--vector", "FILE", "", "",
                "draw lines and polygons from any OGR source (GeoJSON, Shapefile, GeoPackage, KML; any CRS) into a "
                "colour layer of the existing store -o (without SRC)"},
               {"--vector-name", "NAME", "", "the file's name", "vector layer name (letters, digits, - and _)"},
               {"--vector-style", "STYLE", "", "stroke=gold,width=2px",
                "stroke=COLOUR,width=N[px|m],fill=COLOUR|none,opacity=A (COLOUR: #RRGGBB[AA] or an X11 name; polygons "
                "are filled only with fill=)"},
               {"--vector-resolution", "K", "texels", "4", "vector layer texels per height cell, each way"}}),
       0, runBuild, kBuildFooter},
      {"info",
       "what a store holds: CRS, grid, levels, extent, heights, colour layers",
       "STORE",
       "the tile store (a directory)",
       1,
       1,
       {},
       0,
       runInfo,
       ""},
      {"render", "headless ray cast (EGL) of one view or a flight -> PNG / JPEG / TIFF / EXR / video", "STORE",
       "the tile store (with --from-json: the sidecar's unless given); several: cast together on one globe, "
       "each at its place, the finest wins where it covers the ground",
       0, 64,
       concat(kCameraOptions,
              {{"-o", "IMAGE", "", "",
                "the image, by its name: .png, .jpg, .tif (8-bit sRGB) or .exr (half float, linear); with --flight: a "
                "directory, a PATTERN with one %0Nd, or a video (.mp4, .mov, .mkv: H.264; .webm: VP9; .gif) encoded "
                "by ffmpeg at 1/--step frames a second"},
               {"--exr", "EXR", "", "", "float channels: lat, lon, height, col, row, distance, level, steps"},
               {"--from-json", "SHOT.json", "", "", "re-render a viewer screenshot from its sidecar"},
               {"--flight", "F.csv", "", "",
                "render every frame of a flight (t,lat,lon,alt,heading,pitch,roll); several stores: one globe, each "
                "frame settled"},
               {"--step", "S", "s", "1/30", "with --flight: time between frames"},
               {"--sidecar", nullptr, "", "", "also write PNG.json: the store, camera and every option (--from-json)"},
               {"--backend", "auto|gl|cpu", "", "auto",
                "who casts a still: gl (the compute shader through EGL: a GPU, or Mesa's llvmpipe), cpu (the same "
                "traversals in C++ on every core, every level in memory: one store, on the globe or flat, with its "
                "colour layers), auto (gl where a GL 4.5 device is, else cpu)"},
               {"--threads", "N", "threads", "all cores", "--backend cpu: threads casting"},
               {"--quiet", nullptr, "", "", "no summary line"}}),
       render::kCli, runRender, kRenderFooter},
      {"view", "the interactive viewer (GLFW window, HUD, goto, screenshots, scripts)", "STORE",
       "the tile store; several: cast together on one globe, each at its place, the finest wins where it covers the "
       "ground",
       1, 64,
       concat(kCameraOptions, {{"--script", "FILE", "", "", "run viewer commands from FILE, then quit"},
                               {"--play", "F.csv", "", "", "play a flight"},
                               {"--no-vsync", nullptr, "", "", "do not wait for the display's refresh"}}),
       render::kCli, runView, kViewFooter},
      {"los", "line of sight between two places over the terrain: visible, or where the ground blocks it",
       "STORE", "the tile store", 1, 1,
       {{"--from", "PLACE", "", "", "the observer: decimal degrees, DMS, UTM or MGRS (as --goto)"},
        {"--to", "PLACE", "", "", "the target (as --from)"},
        {"--from-height", "H", "m", "2", "the observer's height above the ground (gdal_viewshed's -oz)"},
        {"--to-height", "H", "m", "0", "the target's height above the ground (gdal_viewshed's -tz)"},
        {"--absolute", nullptr, "", "", "the two heights are above the WGS 84 ellipsoid, not the ground"},
        {"--refraction", "K", "", "0.142857",
         "the atmosphere's refraction coefficient: the sight line bends towards the ground with K times the earth's "
         "curvature (1/7: standard, gdal_viewshed's -cc 0.85714; 0: a straight line)"},
        {"--sea-surface", nullptr, "", "", "the sea's surface is the ground, not its floor (stores with bathymetry: ETOPO5)"},
        {"--json", "FILE", "", "", "also write the answer as JSON (places, heights, distances, the block or clearance)"}},
       0, runLos,
       "The line is straight in ECEF, bent by --refraction, so the earth's curvature is exact; the ground is level "
       "0 of the store, bilinear between cell centres as the renderer refines it, its heights made ellipsoidal with EGM96 "
       "where the store's are above the geoid. Sampled every 1/16 of a cell and at every kink of that surface, "
       "the clearance minimised where the line comes within 0.5 m, a crossing bisected to 1 mm.\n"
       "Example: terracast los build/test-stores/srtm3.tcs --from \"57.70, 11.97\" --to \"57.60, 11.60\" "
       "--from-height 30"},
      {"viewshed", "what an observer sees: every level-0 cell within a radius, visible or not -> GeoTIFF", "STORE",
       "the tile store", 1, 1,
       {{"--observer", "PLACE", "", "", "where the observer stands: decimal degrees, DMS, UTM or MGRS (as --goto)"},
        {"--observer-height", "H", "m", "2", "the observer's height above the ground (gdal_viewshed's -oz)"},
        {"--target-height", "H", "m", "0", "each target's height above the ground (gdal_viewshed's -tz)"},
        {"--absolute", nullptr, "", "", "--observer-height is above the WGS 84 ellipsoid, not the ground"},
        {"--radius", "M", "m", "10000", "the farthest target, along the geodesic (gdal_viewshed's -md)"},
        {"--refraction", "K", "", "0.142857",
         "the atmosphere's refraction coefficient (as los; 1/7 is gdal_viewshed's -cc 0.85714; 0: straight lines)"},
        {"--sea-surface", nullptr, "", "", "the sea's surface is the ground, not its floor (stores with bathymetry: ETOPO5)"},
        {"--backend", "auto|gl|cpu", "", "auto",
         "who casts the sight lines: gl (a compute shader through EGL: a GPU, or Mesa's llvmpipe), cpu (every core), "
         "auto (gl where a GL 4.5 device is and the cells are at most 1 km, else cpu)"},
        {"--threads", "N", "threads", "all cores", "--backend cpu: threads casting the sight lines"},
        {"-o", "VIEWSHED.tif", "", "", "the GeoTIFF: one byte per level-0 cell of the window, the store's grid and CRS"},
        {"--visible-value", "V", "", "255", "the value of a visible cell (gdal_viewshed's -vv)"},
        {"--invisible-value", "V", "", "0", "the value of a hidden cell (-iv)"},
        {"--out-of-range-value", "V", "", "0", "beyond the radius or on nodata (-ov)"},
        {"--nodata", "V", "", "none", "tag this value as the GeoTIFF's nodata"}},
       0, runViewshed,
       "Each cell centre within the radius is a target on the ground (plus --target-height); its sight line is tested "
       "exactly against the ground los uses (level 0 bilinear between cell centres, the line straight in ECEF and "
       "bent by --refraction, the earth's curvature exact): cut at every edge of that surface's patches, the "
       "clearance on each is a quadratic, its minimum taken in closed form. On the GPU (a compute shader) or on every core.\n"
       "Example: terracast viewshed build/test-stores/srtm3.tcs --observer \"57.70, 11.97\" --observer-height 30 "
       "--radius 8000 -o viewshed.tif"},
      {"profile", "an elevation profile between two places along the geodesic -> CSV", "STORE", "the tile store", 1, 1,
       {{"--from", "PLACE", "", "", "where the profile starts: decimal degrees, DMS, UTM or MGRS (as --goto)"},
        {"--to", "PLACE", "", "", "where it ends (as --from)"},
        {"--samples", "N", "samples", "one per level-0 cell", "points along the geodesic, both ends included"},
        {"--sea-surface", nullptr, "", "", "the sea's surface is the ground, not its floor (stores with bathymetry: ETOPO5)"},
        {"-o", "PROFILE.csv", "", "", "distance_m,lat,lon,height_m per point (height: the store's, NaN on nodata)"},
        {"--plot", "PNG", "", "", "also draw the profile: height against distance"}},
       0, runProfile,
       "Heights from level 0, bilinear between cell centres (what the renderer draws), in the store's own vertical "
       "datum (terracast info says which); the geodesic from GeographicLib.\n"
       "Example: terracast profile build/test-stores/srtm3.tcs --from \"57.70, 11.97\" --to \"57.60, 11.60\" -o "
       "profile.csv"},
      benchCommand(),
  };
  return cmds;
}

}  // namespace tc::cli
