#include "layers/PointPlaces.h"

#include <cmath>
#include <memory>

#include "geo/Error.h"
#include "layers/OgrOpen.h"

namespace tc::layers {

namespace {

/// The feature's name: a set field called "name" in any case, else its first set string field, else "".
std::string featureName(OGRFeature& f) {
  OGRFeatureDefn* d = f.GetDefnRef();
  int firstText = -1;
  for (int i = 0; i < d->GetFieldCount(); ++i) {
    if (!f.IsFieldSetAndNotNull(i)) continue;
    const OGRFieldDefn* fd = d->GetFieldDefn(i);
    if (EQUAL(fd->GetNameRef(), "name")) return f.GetFieldAsString(i);
    if (firstText < 0 && fd->GetType() == OFTString) firstText = i;
  }
  return firstText >= 0 ? std::string(f.GetFieldAsString(firstText)) : std::string();
}

void addPoints(const OGRGeometry* g, OGRCoordinateTransformation& ct, const std::string& name,
               std::vector<PointPlace>& out) {
  if (!g) return;
  const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
  if (t == wkbPoint) {
    const OGRPoint* p = g->toPoint();
    if (p->IsEmpty()) return;
    double x = p->getX(), y = p->getY();
    if (ct.Transform(1, &x, &y) && std::isfinite(x) && std::isfinite(y) && std::abs(y) <= 90)
      out.push_back({y, x, name});
  } else if (t == wkbMultiPoint || t == wkbGeometryCollection) {
    for (const OGRGeometry* part : *g->toGeometryCollection()) addPoints(part, ct, name, out);
  }
}

}  // namespace

std::vector<PointPlace> readPointPlaces(const std::string& path) {
  const std::unique_ptr<GDALDataset> ds = openVectorSource(path, " of points");
  OGRSpatialReference wgs84 = wgs84Lonlat();
  std::vector<PointPlace> out;
  for (OGRLayer* layer : ds->GetLayers()) {
    const OGRSpatialReference* srcSrs = layer->GetSpatialRef();
    OGRSpatialReference src = srcSrs ? *srcSrs : wgs84;
    src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&src, &wgs84));
    if (!ct) throw Error(path + ": layer " + layer->GetName() + ": its CRS cannot be transformed to WGS 84");
    layer->ResetReading();
    for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f; f.reset(layer->GetNextFeature()))
      addPoints(f->GetGeometryRef(), *ct, featureName(*f), out);
  }
  if (out.empty()) throw Error(path + ": no points in it (placemarks are points; lines and polygons: build --vector)");
  return out;
}

}  // namespace tc::layers
