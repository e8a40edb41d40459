// Writes N synthetic measurement rows (plausible sightings over one point)
// for timing `eocal geolocate` file to file.
//
//   make_bench_measurements N OUT.csv
#include <iostream>
#include <random>
#include <string>

#include "bench_rows.h"
#include "eocal/io/atomic_file.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_bench_measurements N OUT.csv\n";
    return 2;
  }
  const long n = std::stol(argv[1]);
  std::mt19937_64 rng(1);
  eocal::io::AtomicOutputFile out(argv[2]);
  out.Write(std::string(eocal::bench::kBenchRowsHeader) + "\n");
  for (long i = 0; i < n; ++i) out.Write(eocal::bench::BenchRow(i, rng) + "\n");
  out.Commit();
  return 0;
}
