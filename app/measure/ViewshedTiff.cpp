#include <cpl_vsi.h>
#include <gdal.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "app/measure/Viewshed.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"

// The viewshed's GeoTIFF (GDAL), apart from the viewshed itself so that the device build, which
// links no GDAL, can cast viewsheds (terracast-device bench viewshed).
namespace tc::measure {

void writeViewshedTiff(const std::string& path, const GroundModel& ground, const Viewshed& v, const int values[3],
                       int nodata) {
  GDALAllRegister();
  std::vector<uint8_t> px(v.cells.size());
  for (size_t k = 0; k < px.size(); ++k)
    px[k] = uint8_t(values[v.cells[k] == Viewshed::kVisible ? 0 : v.cells[k] == Viewshed::kInvisible ? 1 : 2]);
  GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", int(v.width), int(v.height), 1, GDT_Byte, nullptr);
  if (!mem) throw Error(path + ": GDAL cannot make the viewshed raster (" + CPLGetLastErrorMsg() + ")");
  const geo::GeoTransform& g = ground.georef().transform();
  double gt[6] = {g.x0 + double(v.col0) * g.dx, g.dx, 0, g.y0 + double(v.row0) * g.dy, 0, g.dy};
  GDALSetGeoTransform(mem, gt);
  GDALSetProjection(mem, ground.georef().crs().gdalDefinition().c_str());
  GDALRasterBandH band = GDALGetRasterBand(mem, 1);
  CPLErr e = GDALRasterIO(band, GF_Write, 0, 0, int(v.width), int(v.height), px.data(), int(v.width), int(v.height),
                          GDT_Byte, 0, 0);
  if (nodata >= 0) GDALSetRasterNoDataValue(band, nodata);
  GDALSetDescription(band, "visibility");
  const std::string vsi = "/vsimem/tc_viewshed_" + std::to_string(uintptr_t(&v)) + ".tif";
  const char* opts[] = {"COMPRESS=DEFLATE", "TILED=YES", nullptr};
  GDALDatasetH tif = e == CE_None ? GDALCreateCopy(GDALGetDriverByName("GTiff"), vsi.c_str(), mem, FALSE,
                                                   const_cast<char**>(opts), nullptr, nullptr)
                                  : nullptr;
  GDALClose(mem);
  if (!tif) throw Error(path + ": GDAL cannot write the GeoTIFF (" + CPLGetLastErrorMsg() + ")");
  GDALClose(tif);
  vsi_l_offset bytes = 0;
  GByte* buf = VSIGetMemFileBuffer(vsi.c_str(), &bytes, FALSE);
  try {
    if (!buf || bytes == 0) throw Error(path + ": GDAL wrote no GeoTIFF");
    geo::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buf), size_t(bytes)));
  } catch (...) {
    VSIUnlink(vsi.c_str());
    throw;
  }
  VSIUnlink(vsi.c_str());
}

}  // namespace tc::measure
