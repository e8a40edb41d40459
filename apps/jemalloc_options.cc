// jemalloc's options, read once at its first allocation (jemalloc(3),
// "TUNING"). Linked only when EOCAL_JEMALLOC is on.
//
// thp:always: the heap is backed by transparent huge pages even where the
// kernel's THP mode is "madvise" (Debian's default), so that the ~120 MB a
// 10^5-sighting calibration touches costs ~60 page faults instead of ~30000
// (measured: the whole process 1.2 s -> 0.75 s, tests/bench/README.md).
// metadata_thp:auto lets jemalloc's own metadata follow once it is large.
// A user can still override either with the MALLOC_CONF environment variable,
// which jemalloc reads after this string.
extern "C" {
// NOLINTNEXTLINE: the name and type are jemalloc's interface.
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
