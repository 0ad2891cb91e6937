// bench_rings: labmm's Ring<T, N> against the peers' SPSC queues, boost::lockfree::spsc_queue
// (compile-time capacity) and moodycamel::ReaderWriterQueue (pre-sized, try_enqueue), in the same
// run, producer and consumer pinned to CPUs 0 and 1. The harness's shared words (ready, stop,
// the consumer's counters) sit on cache lines of their own; --compare-harness also runs the
// packed layout of before, side by side, to show what measuring the harness cost.
//   throughput: for --seconds the producer pushes 64-bit values as fast as it can and the
//               consumer pops them (checking their order); million items per second.
//   round trip: a ping queue and a pong queue; one thread sends a value and waits for its echo.
// Each measurement is repeated --repeats times, the queues interleaved within a repeat, and the
// medians reported (the hypervisor moves vCPUs, so single runs flip order). The last lines are
// RESULT lines; ratios are ours / peer's. Threads run at nice -20 (see pin()).
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <readerwriterqueue/readerwriterqueue.h>
#include <boost/lockfree/spsc_queue.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "labmm/core/runtime/ring.hpp"
#include "labmm/drivers/linux/rt_thread.hpp"

namespace rt = labmm::core::runtime;
namespace lx = labmm::drivers::linux;

namespace {
constexpr std::size_t kCapacity = 1024;

// One interface over the three queues, resolved at compile time.
struct LabmmRing {
  static constexpr const char* kName = "labmm_ring";
  rt::Ring<std::uint64_t, kCapacity> q;
  bool push(std::uint64_t v) { return q.try_push(v); }
  bool pop(std::uint64_t& v) { return q.try_pop(v); }
};
struct BoostSpsc {
  static constexpr const char* kName = "boost_spsc";
  boost::lockfree::spsc_queue<std::uint64_t, boost::lockfree::capacity<kCapacity>> q;
  bool push(std::uint64_t v) { return q.push(v); }
  bool pop(std::uint64_t& v) { return q.pop(v); }
};
struct Moodycamel {
  static constexpr const char* kName = "moodycamel";
  // The author's single-producer single-consumer queue (readerwriterqueue), not his MPMC
  // ConcurrentQueue: pre-sized, and try_enqueue never allocates (it fails when full, like a
  // ring), as its README recommends for real-time use.
  moodycamel::ReaderWriterQueue<std::uint64_t> q{kCapacity};
  bool push(std::uint64_t v) { return q.try_enqueue(v); }
  bool pop(std::uint64_t& v) { return q.try_dequeue(v); }
};

// Pinned, and nice -20 rather than SCHED_FIFO: both threads spin, and a spinning FIFO thread is
// throttled for 50 ms a second; nice -20 keeps the compilers of a shared machine from halving
// the figures without stalling them altogether.
void pin(int cpu) {
  lx::RtRequest r;
  r.cpu = cpu;
  const auto res = lx::configure_current_thread(r);
  if (!res.warnings.empty()) std::fprintf(stderr, "bench_rings: %s", res.warnings.c_str());
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  if (setpriority(PRIO_PROCESS, tid, -20) != 0)
    std::fprintf(stderr, "bench_rings: nice -20 refused\n");
}

// What a spinning side does when the queue is empty or full, for every queue alike: a pause
// instruction, so that the waiting core does not keep stealing the index's cache line.
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The harness's own shared words. Padded: each on a cache line of its own, so the producer's
// read of `stop` and the consumer's stores of its counters share no line with each other or with
// a queue; the counters are the consumer's locals until it stops. Packed: the layout the
// benchmark had before (adjacent words the consumer writes on every pop, beside the `stop` the
// producer reads on every push), kept with --compare-harness to show what it cost.
struct alignas(64) PaddedFlag {
  std::atomic<bool> v{false};
};
struct alignas(64) PaddedCount {
  std::atomic<int> v{0};
};

// Items moved in `seconds`: the consumer pops (checking order) until the time is up, then stops
// the producer. Bounded in time, so a slow peer on a loaded machine does not stretch the run.
template <typename Q, bool kPacked>
double throughput_mitems(double seconds) {
  auto q = std::make_unique<Q>();
  struct Packed {
    std::atomic<int> ready{0};
    std::atomic<bool> stop{false};
    std::uint64_t bad = 0;
    std::uint64_t popped = 0;
  };
  struct Padded {
    PaddedCount ready;
    PaddedFlag stop;
  };
  auto shared = std::make_unique<std::conditional_t<kPacked, Packed, Padded>>();
  const auto ready = [&]() -> std::atomic<int>& {
    if constexpr (kPacked) {
      return shared->ready;
    } else {
      return shared->ready.v;
    }
  };
  const auto stop = [&]() -> std::atomic<bool>& {
    if constexpr (kPacked) {
      return shared->stop;
    } else {
      return shared->stop.v;
    }
  };
  std::uint64_t bad_out = 0;
  std::uint64_t popped_out = 0;
  std::int64_t t0 = 0;
  std::int64_t t1 = 0;
  const auto span_ns = static_cast<std::int64_t>(seconds * 1e9);
  std::thread consumer([&] {
    pin(1);
    ready().fetch_add(1);
    while (ready().load() < 2) {
    }
    std::uint64_t local_bad = 0;
    std::uint64_t local_popped = 0;
    std::uint64_t& bad = [&]() -> std::uint64_t& {
      if constexpr (kPacked) {
        return shared->bad;
      } else {
        return local_bad;
      }
    }();
    std::uint64_t& popped = [&]() -> std::uint64_t& {
      if constexpr (kPacked) {
        return shared->popped;
      } else {
        return local_popped;
      }
    }();
    const std::int64_t start = now_ns();
    std::int64_t end = start;
    std::uint64_t v = 0;
    for (std::uint64_t k = 0;; ++k) {
      if (q->pop(v)) {
        bad += v != popped;
        ++popped;
      } else {
        relax();
      }
      if ((k & 4095) == 0 && (end = now_ns()) - start >= span_ns) break;
    }
    stop().store(true);
    t0 = start;
    t1 = end;
    bad_out = bad;
    popped_out = popped;
  });
  pin(0);
  ready().fetch_add(1);
  while (ready().load() < 2) {
  }
  for (std::uint64_t i = 0; !stop().load(std::memory_order_relaxed);) {
    if (q->push(i)) {
      ++i;
    } else {
      relax();
    }
  }
  consumer.join();
  if (bad_out != 0) {
    std::fprintf(stderr, "bench_rings: %s delivered %llu values out of order\n", Q::kName,
                 static_cast<unsigned long long>(bad_out));
    std::exit(1);
  }
  return static_cast<double>(popped_out) / (static_cast<double>(t1 - t0) / 1e3);
}

struct Rtt {
  double p50_ns = 0;
  double p99_ns = 0;
};

template <typename Q>
Rtt round_trip(std::uint64_t trips) {
  auto ping = std::make_unique<Q>();
  auto pong = std::make_unique<Q>();
  std::vector<std::int64_t> samples(trips);
  std::atomic<bool> ready{false};
  std::thread echo([&] {
    pin(1);
    ready.store(true);
    std::uint64_t v = 0;
    for (std::uint64_t i = 0; i < trips; ++i) {
      while (!ping->pop(v)) relax();
      while (!pong->push(v)) relax();
    }
  });
  pin(0);
  while (!ready.load()) {
  }
  std::uint64_t v = 0;
  for (std::uint64_t i = 0; i < trips; ++i) {
    const std::int64_t t0 = now_ns();
    while (!ping->push(i)) relax();
    while (!pong->pop(v)) relax();
    samples[i] = now_ns() - t0;
  }
  echo.join();
  std::sort(samples.begin(), samples.end());
  return {static_cast<double>(samples[trips / 2]), static_cast<double>(samples[trips * 99 / 100])};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Figures {
  std::vector<double> mitems, p50, p99;
};

template <typename Q>
void measure(Figures& f, Figures& packed, bool compare_harness, double seconds,
             std::uint64_t trips) {
  if (compare_harness) {
    packed.mitems.push_back(throughput_mitems<Q, true>(seconds));
    std::fprintf(stderr, "  %-11s %8.1f Mitems/s  (packed harness)\n", Q::kName,
                 packed.mitems.back());
  }
  f.mitems.push_back(throughput_mitems<Q, false>(seconds));
  const Rtt r = round_trip<Q>(trips);
  f.p50.push_back(r.p50_ns);
  f.p99.push_back(r.p99_ns);
  std::fprintf(stderr, "  %-11s %8.1f Mitems/s  rtt p50 %6.0f ns  p99 %7.0f ns\n", Q::kName,
               f.mitems.back(), r.p50_ns, r.p99_ns);
}
}  // namespace

int main(int argc, char** argv) {
  double seconds = 1.0;
  std::uint64_t trips = 200'000;
  int repeats = 5;
  bool compare_harness = false;
  for (int i = 1; i < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--compare-harness") {
      compare_harness = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) a.clear();
    if (a == "--seconds")
      seconds = std::atof(argv[i + 1]);
    else if (a == "--trips")
      trips = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--repeats")
      repeats = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr,
                   "usage: bench_rings [--seconds S] [--trips N] [--repeats N] "
                   "[--compare-harness]\n");
      return 2;
    }
  }
  if (lx::available_cpus() < 2) {
    std::fprintf(stderr, "bench_rings: needs 2 CPUs\n");
    return 1;
  }
  Figures ours, boost, moody, ours_packed, boost_packed, moody_packed;
  for (int r = 0; r < repeats; ++r) {
    std::fprintf(stderr, "repeat %d/%d (%.1f s of throughput, %llu round trips)\n", r + 1, repeats,
                 seconds, static_cast<unsigned long long>(trips));
    // Rotate the order so that no queue always runs first after a vCPU migration.
    for (int k = 0; k < 3; ++k) {
      switch ((r + k) % 3) {
        case 0:
          measure<LabmmRing>(ours, ours_packed, compare_harness, seconds, trips);
          break;
        case 1:
          measure<BoostSpsc>(boost, boost_packed, compare_harness, seconds, trips);
          break;
        default:
          measure<Moodycamel>(moody, moody_packed, compare_harness, seconds, trips);
          break;
      }
    }
  }
  if (compare_harness) {
    std::printf("RESULT ring_throughput_packed_harness_mitems_per_s %.1f Mitems/s\n",
                median(ours_packed.mitems));
    std::printf("RESULT boost_throughput_packed_harness_mitems_per_s %.1f Mitems/s\n",
                median(boost_packed.mitems));
    std::printf("RESULT moodycamel_throughput_packed_harness_mitems_per_s %.1f Mitems/s\n",
                median(moody_packed.mitems));
  }
  std::printf("RESULT ring_throughput_mitems_per_s %.1f Mitems/s\n", median(ours.mitems));
  std::printf("RESULT boost_throughput_mitems_per_s %.1f Mitems/s\n", median(boost.mitems));
  std::printf("RESULT moodycamel_throughput_mitems_per_s %.1f Mitems/s\n", median(moody.mitems));
  std::printf("RESULT ring_rtt_ns_p50 %.0f ns\n", median(ours.p50));
  std::printf("RESULT ring_rtt_ns_p99 %.0f ns\n", median(ours.p99));
  std::printf("RESULT boost_rtt_ns_p50 %.0f ns\n", median(boost.p50));
  std::printf("RESULT boost_rtt_ns_p99 %.0f ns\n", median(boost.p99));
  std::printf("RESULT moodycamel_rtt_ns_p50 %.0f ns\n", median(moody.p50));
  std::printf("RESULT moodycamel_rtt_ns_p99 %.0f ns\n", median(moody.p99));
  std::printf("RESULT ring_vs_moodycamel_throughput_ratio %.3f x\n",
              median(ours.mitems) / median(moody.mitems));
  std::printf("RESULT ring_vs_moodycamel_rtt_p50_ratio %.3f x\n",
              median(ours.p50) / median(moody.p50));
  std::printf("RESULT ring_vs_boost_throughput_ratio %.3f x\n",
              median(ours.mitems) / median(boost.mitems));
  std::printf("RESULT ring_vs_boost_rtt_p50_ratio %.3f x\n", median(ours.p50) / median(boost.p50));
  return 0;
}
