// One row of `eocal geolocate`, in memory: what the libraries cost on their
// own, on one core (std::from_chars on ten numbers, std::to_chars on three;
// the model with GeographicLib both ways is bench_model's
// BM_ModelToGeodetic), and what the whole row costs with eocal's code, on
// one core and two. On two cores the file-to-file rate cannot beat
// 2 / (the libraries' three costs), whatever eocal's own code and the
// kernel's copies of the files cost: targets.sh prints that bound beside
// geolocate's figure; README.md, "Where a geolocate row's time goes".
//
//   build/tests/bench/bench_geolocate_row
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "bench_rows.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/csv_row.h"
#include "eocal/io/geolocate_file.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace {

constexpr std::size_t kRows = 4096;
// About one of geolocate's batches of output text.
constexpr std::size_t kOutputBytes = 2 << 20;

std::vector<std::string> MakeRows(std::size_t n = kRows) {
  std::mt19937_64 rng(1);
  std::vector<std::string> rows;
  for (std::size_t i = 0; i < n; ++i)
    rows.push_back(eocal::bench::BenchRow(static_cast<long>(i), rng));
  return rows;
}

// The numeric fields of every row (all but target_id and route), split.
std::vector<std::string_view> NumberFields(const std::vector<std::string>& rows) {
  std::vector<std::string_view> fields;
  for (const std::string& row : rows) {
    std::string_view rest = row;
    for (int column = 0;; ++column) {
      const std::size_t comma = rest.find(',');
      if (column != 0 && column != 2) fields.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return fields;
}

// The libraries alone: std::from_chars on a row's ten numbers.
void BM_RowNumbersFromChars(benchmark::State& state) {
  const std::vector<std::string> rows = MakeRows();
  const std::vector<std::string_view> fields = NumberFields(rows);
  for (auto _ : state) {
    for (const std::string_view f : fields) {
      double x;
      const auto result = std::from_chars(f.data(), f.data() + f.size(), x);
      benchmark::DoNotOptimize(x);
      benchmark::DoNotOptimize(result.ptr);
    }
  }
  state.SetItemsProcessed(state.iterations() * kRows);  // rows, ten numbers each
}
BENCHMARK(BM_RowNumbersFromChars);

// The libraries alone: std::to_chars, shortest form, on a row's three
// target numbers.
void BM_TargetNumbersToChars(benchmark::State& state) {
  const std::vector<std::string> rows = MakeRows();
  const std::vector<std::string_view> fields = NumberFields(rows);
  // Each row's lat, lon and height (fields 1-3 of its ten), moved to a
  // target's magnitudes.
  const double offsets[3] = {0.01, -0.01, -3000};
  std::vector<double> targets;
  for (std::size_t i = 0; i < kRows; ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::string_view f = fields[10 * i + 1 + k];
      double v;
      std::from_chars(f.data(), f.data() + f.size(), v);
      targets.push_back(v + offsets[k]);
    }
  }
  char buffer[32];
  for (auto _ : state) {
    for (const double x : targets) {
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
      benchmark::DoNotOptimize(result.ptr);
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(state.iterations() * kRows);  // rows, three numbers each
}
BENCHMARK(BM_TargetNumbersToChars);

// eocal's whole row, in memory: split, check and convert the fields
// (CsvRow, MeasurementReader::Parse), the model and GeographicLib both
// ways, the row and its three target columns appended to an output text
// (cleared every 2 MiB, as geolocate writes out a batch). What geolocate
// does per row, less the file's reading and writing. The argument is the
// number of rows gone through: 4096 (1 MB) stay in the caches; 2^18
// (60 MB) stream from memory, as a large file's rows do.
void BM_GeolocateRowInMemory(benchmark::State& state) {
  const std::vector<std::string> rows = MakeRows(static_cast<std::size_t>(state.range(0)));
  const std::string path = "/tmp/eocal_bench_geolocate_row_" + std::to_string(::getpid()) + "_" +
                           std::to_string(state.thread_index()) + ".csv";
  std::ofstream(path) << eocal::bench::kBenchRowsHeader << '\n' << rows.front() << '\n';
  {
    const eocal::io::MeasurementReader reader(path);
    std::remove(path.c_str());
    const eocal::geo::Geolocator geolocator(
        eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097));
    eocal::io::CsvRow row = reader.NewRow();
    eocal::io::Measurement m;
    eocal::io::AngleSpread spread;
    std::string out;
    for (auto _ : state) {
      out.clear();
      std::size_t line = 2;
      for (const std::string& text : rows) {
        if (out.size() > kOutputBytes) out.clear();  // written out, as geolocate does a batch
        row.Assign(text, line++);
        reader.Parse(row, m, spread);
        const eocal::geo::Geodetic target =
            eocal::geo::GeodeticFromEcef(geolocator.LocateInEcef(m.sighting));
        out.append(text);
        eocal::io::AppendTargetColumns(target, out);
        out.push_back('\n');
      }
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GeolocateRowInMemory)->Arg(kRows)->Arg(1 << 18)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
