// Writes a W x W terrain GeoTIFF (32-bit floats, 256 x 256 tiles, DEFLATE)
// and N angle-only sightings of points on it, for timing `geolocate --dem`
// (tests/bench/geolocate_dem.sh). The terrain: 5.6 m pixels (0.00005 deg)
// from 45 N 10 E, hills 300 m high over 3 km with 20 m ripples, so that a
// line of sight crosses many pixels; the sightings look at random points
// 3-8 km away from 2.5-4 km up, through a level platform. In `track`
// order (the default) the sightings sweep the terrain as a recording does
// (each target a few tens of metres from the one before, in lawn-mower
// passes); in `random` order each is anywhere: the worst case for the
// DEM's caches.
//
// The tiles are DEFLATE-compressed unless the fifth argument is NONE.
//
//   make_bench_dem W N OUT_PREFIX [track|random] [DEFLATE|NONE]    -> OUT_PREFIX.tif, OUT_PREFIX.csv
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "eocal/geo/pointing.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"

namespace {
constexpr double kLon0 = 10.0, kLat0 = 45.5, kStep = 0.00005;
double Terrain(double lon, double lat) {
  const double x = (lon - kLon0) * 78700, y = (kLat0 - lat) * 111100;
  return 500 + 300 * std::sin(x / 3000) * std::cos(y / 2000) + 20 * std::sin(x / 97) * std::sin(y / 131);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || argc > 6) {
    std::fprintf(stderr, "usage: make_bench_dem W N OUT_PREFIX [track|random] [DEFLATE|NONE]\n");
    return 2;
  }
  const bool random_order = argc >= 5 && std::string(argv[4]) == "random";
  const std::string compression = "COMPRESS=" + std::string(argc == 6 ? argv[5] : "DEFLATE");
  const int w = std::atoi(argv[1]);
  const long n = std::atol(argv[2]);
  const std::string prefix = argv[3];
  GDALAllRegister();
  const char* options[] = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", compression.c_str(), "BIGTIFF=IF_SAFER", nullptr};
  GDALDataset* d = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      (prefix + ".tif").c_str(), w, w, 1, GDT_Float32, const_cast<char**>(options));
  if (d == nullptr) {
    std::fprintf(stderr, "make_bench_dem: GDAL cannot create %s.tif\n", prefix.c_str());
    return 1;
  }
  double transform[6] = {kLon0, kStep, 0, kLat0, 0, -kStep};
  d->SetGeoTransform(transform);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  d->SetSpatialRef(&wgs84);
  std::vector<float> rows(static_cast<std::size_t>(w) * 256);
  for (int y0 = 0; y0 < w; y0 += 256) {
    const int h = std::min(256, w - y0);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        rows[static_cast<std::size_t>(r) * w + c] =
            static_cast<float>(Terrain(kLon0 + kStep * (c + 0.5), kLat0 - kStep * (y0 + r + 0.5)));
      }
    }
    if (d->GetRasterBand(1)->RasterIO(GF_Write, 0, y0, w, h, rows.data(), w, h, GDT_Float32, 0, 0, nullptr) != CE_None) {
      return 1;
    }
  }
  GDALClose(d);

  using eocal::geo::kDegPerRad;
  using eocal::geo::kRadPerDeg;
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> u(0, 1);
  const double span = w * kStep;
  eocal::io::AtomicOutputFile out(prefix + ".csv");
  std::string text = "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n";
  const eocal::geo::SensorModel model = eocal::geo::SensorModelFrom(eocal::geo::SensorVector::Zero());
  for (long k = 0; k < n; ++k) {
    // Track order: sqrt(N) passes of sqrt(N) targets each over the middle 60 %.
    const long passes = std::max(1L, static_cast<long>(std::sqrt(static_cast<double>(n))));
    const double along = static_cast<double>(k % passes) / passes, across = static_cast<double>(k / passes) / passes;
    const double fx = random_order ? u(rng) : ((k / passes) % 2 == 0 ? along : 1 - along);
    const double fy = random_order ? u(rng) : across;
    const double lon = kLon0 + span * (0.2 + 0.6 * fx), lat = kLat0 - span * (0.2 + 0.6 * fy);
    const eocal::geo::Geodetic target{lat * kRadPerDeg, lon * kRadPerDeg, Terrain(lon, lat)};
    const eocal::geo::EnuFrame at(target);
    const double bearing = random_order ? 2 * M_PI * u(rng) : 2 * M_PI * (k % 10000) / 10000.0;
    const double distance = 3000 + 5000 * u(rng);
    const eocal::geo::Geodetic platform = eocal::geo::GeodeticFromEcef(
        at.EcefFromEnu({distance * std::sin(bearing), distance * std::cos(bearing), 2500 + 1500 * u(rng)}));
    eocal::geo::Sighting s;
    s.lat_rad = platform.lat_rad;
    s.lon_rad = platform.lon_rad;
    s.height_m = platform.height_m;
    s.yaw_rad = 2 * M_PI * u(rng);
    const auto reading = eocal::geo::PointAt(s, eocal::geo::EcefFromGeodetic(platform),
                                             eocal::geo::EcefFromGeodetic(target), model);
    for (const double v : {platform.lat_rad * kDegPerRad, platform.lon_rad * kDegPerRad, platform.height_m}) {
      eocal::io::AppendDouble(v, text);
      text.push_back(',');
    }
    text.append("0,0,");
    eocal::io::AppendDouble(s.yaw_rad * kDegPerRad, text);
    text.push_back(',');
    eocal::io::AppendDouble(reading.gimbal_azimuth_rad * kDegPerRad, text);
    text.push_back(',');
    eocal::io::AppendDouble(reading.gimbal_pitch_rad * kDegPerRad, text);
    text.append(",\n");
    if (text.size() > (1 << 20)) {
      out.Write(text);
      text.clear();
    }
  }
  out.Write(text);
  out.Commit();
  std::printf("%d x %d DEM -> %s.tif; %ld angle-only sightings -> %s.csv\n", w, w, prefix.c_str(), n, prefix.c_str());
  return 0;
}
