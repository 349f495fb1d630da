// Coarse-graining throughput against the speed of merely reading the same bytes.
//
// Writes synthetic LIGGGHTS dumps (particle frames as text and in the binary layout, contact frames
// of compute pair/gran/local as text — LIGGGHTS' dump local has no binary form) and times, on the
// same files, hot in the page cache, median of --repeats runs:
//   read      fread of the bytes into a buffer (the floor any tool pays)
//   frames    FrameReader: the bytes split into frames (what gwflow cg reads before parsing)
//   parse     frames + number parsing, one thread
//   cg        the whole `gwflow cg` pipeline (parse, kernels, contacts, block averages), 1 and 2 threads
// usage: cg_throughput [--records N] [--text-records N] [--dir D] [--repeats R] [--csv FILE]
#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "gwflow/coarsegrain/coarse_grain.hpp"
#include "gwflow/coarsegrain/dump.hpp"

namespace cg = gwflow::cg;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kColumns{"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz",
                                        "omegax", "omegay", "omegaz", "fx", "fy", "fz"};
constexpr double kLx = 0.04, kLy = 0.02, kLz = 0.06, kR = 1e-3;

struct Frame {
  std::vector<double> p;  // rows × 16
  std::vector<double> c;  // rows × 35
};

Frame make_frame(std::mt19937& rng, int n, int step, double contacts_per_particle) {
  Frame f;
  std::uniform_real_distribution<double> ux(0, kLx), uy(0, kLy), uz(2 * kR, 0.6 * kLz), u(-1, 1);
  std::normal_distribution<double> nv(0, 0.05);
  const double m = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
  for (int i = 0; i < n; ++i) {
    const double z = uz(rng);
    f.p.insert(f.p.end(), {double(i + 1), 2.0, kR, m, ux(rng), uy(rng), z, 20 * z + nv(rng), nv(rng), nv(rng), nv(rng), nv(rng),
                           nv(rng), 1e-4 * u(rng), 1e-4 * u(rng), -m * 9.81});
  }
  const int nc = static_cast<int>(contacts_per_particle * n);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int k = 0; k < nc; ++k) {
    const int i = pick(rng);
    const double* a = &f.p[static_cast<std::size_t>(i) * 16];
    double dir[3] = {u(rng), u(rng), u(rng)};
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]) + 1e-12;
    std::vector<double> row(35, 0.0);
    for (int d = 0; d < 3; ++d) {
      row[d] = a[4 + d];
      row[3 + d] = a[4 + d] + 1.99 * kR * dir[d] / len;
    }
    row[12] = i + 1;
    row[13] = pick(rng) + 1;
    for (int d = 0; d < 3; ++d) row[15 + d] = 1e-3 * u(rng);
    f.c.insert(f.c.end(), row.begin(), row.end());
  }
  (void)step;
  return f;
}

void write_text(std::FILE* fp, int step, const std::vector<double>& v, std::size_t ncol, const char* what,
                const std::vector<std::string>& names) {
  const std::size_t rows = v.size() / ncol;
  std::fprintf(fp, "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF %s\n%zu\nITEM: BOX BOUNDS pp pp ff\n0 %g\n0 %g\n0 %g\nITEM: %s", step,
               what, rows, kLx, kLy, kLz, std::string(what) == "ATOMS" ? "ATOMS" : "ENTRIES");
  for (const auto& n : names) std::fprintf(fp, " %s", n.c_str());
  std::fprintf(fp, "\n");
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < ncol; ++c) std::fprintf(fp, c ? " %g" : "%g", v[r * ncol + c]);
    std::fputc('\n', fp);
  }
}

void write_binary(std::FILE* fp, int step, const std::vector<double>& v) {
  const std::int64_t ts = step, n = static_cast<std::int64_t>(v.size() / 16);
  const int tri = 0, bnd[6] = {0, 0, 0, 0, 1, 1}, size_one = 16, nchunk = 1, count = static_cast<int>(v.size());
  const double box[6] = {0, kLx, 0, kLy, 0, kLz};
  std::fwrite(&ts, 8, 1, fp);
  std::fwrite(&n, 8, 1, fp);
  std::fwrite(&tri, 4, 1, fp);
  std::fwrite(bnd, 4, 6, fp);
  std::fwrite(box, 8, 6, fp);
  std::fwrite(&size_one, 4, 1, fp);
  std::fwrite(&nchunk, 4, 1, fp);
  std::fwrite(&count, 4, 1, fp);
  std::fwrite(v.data(), 8, v.size(), fp);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class F>
double median_time(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::uint64_t bytes_of(const std::vector<std::string>& files) {
  std::uint64_t b = 0;
  for (const auto& f : files) b += fs::file_size(f);
  return b;
}

}  // namespace

int run(int argc, char** argv) {
  long long records = 10'000'000, text_records = 1'000'000;
  int repeats = 3, per_frame = 5000;
  std::string dir = (fs::temp_directory_path() / "gwflow_cg_bench").string(), csv_path = "docs/data/cg_throughput.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--records") records = std::stoll(v);
    else if (k == "--text-records") text_records = std::stoll(v);
    else if (k == "--dir") dir = v;
    else if (k == "--repeats") repeats = std::stoi(v);
    else if (k == "--csv") csv_path = v;
    else {
      fmt::print(stderr, "unknown option {}\n", k);
      return 2;
    }
  }
  fs::create_directories(dir);
  const std::string bin = dir + "/particles.bin", ptxt = dir + "/particles.txt", ctxt = dir + "/contacts.txt";
  const auto contact_names = cg::contact_columns(cg::all_contact_keywords());
  std::vector<std::string> numbered;
  for (int i = 1; i <= 35; ++i) numbered.push_back(fmt::format("c_pgl[{}]", i));
  {
    std::mt19937 rng(1);
    std::FILE* fb = std::fopen(bin.c_str(), "wb");
    std::FILE* fp = std::fopen(ptxt.c_str(), "w");
    std::FILE* fc = std::fopen(ctxt.c_str(), "w");
    const long long frames = records / per_frame, text_frames = text_records / per_frame;
    for (long long k = 0; k < frames; ++k) {
      const Frame f = make_frame(rng, per_frame, int(k + 1) * 1000, k < text_frames ? 2.5 : 0.0);
      write_binary(fb, int(k + 1) * 1000, f.p);
      if (k < text_frames) {
        write_text(fp, int(k + 1) * 1000, f.p, 16, "ATOMS", kColumns);
        write_text(fc, int(k + 1) * 1000, f.c, 35, "ENTRIES", numbered);
      }
    }
    std::fclose(fb);
    std::fclose(fp);
    std::fclose(fc);
  }

  auto out = fmt::output_file(csv_path);
  out.print("dataset,stage,threads,records,bytes,seconds,records_per_s,MB_per_s\n");
  auto report = [&](const std::string& dataset, const std::string& stage, int threads, double recs, std::uint64_t bytes,
                    double s) {
    out.print("{},{},{},{:.0f},{},{:.4f},{:.4e},{:.1f}\n", dataset, stage, threads, recs, bytes, s, recs / s, bytes / s / 1e6);
    fmt::print("{:<22} {:<7} {} thread(s): {:8.3f} s  {:10.3e} records/s  {:8.1f} MB/s\n", dataset, stage, threads, s, recs / s,
               bytes / s / 1e6);
  };

  struct Dataset {
    std::string name;
    std::vector<std::string> particles, contacts;
    std::vector<std::string> columns;
  };
  const std::vector<Dataset> sets{{"binary particles", {bin}, {}, kColumns},
                                  {"text particles+contacts", {ptxt}, {ctxt}, {}}};
  for (const auto& d : sets) {
    if ((d.contacts.empty() ? records : text_records) < per_frame) continue;  // no frame written
    std::vector<std::string> all = d.particles;
    all.insert(all.end(), d.contacts.begin(), d.contacts.end());
    const std::uint64_t bytes = bytes_of(all);
    // Records of both kinds, counted once by reading.
    double recs = 0;
    {
      for (const auto& files : {d.particles, d.contacts}) {
        if (files.empty()) continue;
        cg::FrameReader r(files, files == d.contacts ? contact_names : d.columns);
        cg::RawFrame f;
        while (r.next(f)) recs += static_cast<double>(f.rows);
      }
    }
    std::vector<char> buf(1 << 22);
    report(d.name, "read", 1, recs, bytes, median_time(repeats, [&] {
             for (const auto& f : all) {
               std::FILE* fp = std::fopen(f.c_str(), "rb");
               while (std::fread(buf.data(), 1, buf.size(), fp) == buf.size()) {
               }
               std::fclose(fp);
             }
           }));
    report(d.name, "frames", 1, recs, bytes, median_time(repeats, [&] {
             for (const auto& files : {d.particles, d.contacts}) {
               if (files.empty()) continue;
               cg::FrameReader r(files, files == d.contacts ? contact_names : d.columns);
               cg::RawFrame f;
               while (r.next(f)) {
               }
             }
           }));
    report(d.name, "parse", 1, recs, bytes, median_time(repeats, [&] {
             for (const auto& files : {d.particles, d.contacts}) {
               if (files.empty()) continue;
               cg::FrameReader r(files, files == d.contacts ? contact_names : d.columns);
               cg::RawFrame f;
               while (r.next(f)) {
                 if (files == d.contacts) f.columns = contact_names;
                 (void)cg::parse_frame(f);
               }
             }
           }));
    for (int threads : {1, 2}) {
      cg::CoarseGrainOptions o;
      o.particle_files = d.particles;
      o.contact_files = d.contacts;
      o.particle_columns = d.columns;
      o.threads = threads;
      o.progress = false;
      report(d.name, "cg", threads, recs, bytes, median_time(repeats, [&] { (void)cg::coarse_grain(o); }));
    }
  }
  fmt::print("wrote {}\n", csv_path);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // e.g. a --csv path that cannot be written
    fmt::print(stderr, "cg_throughput: {}\n", e.what());
    return 2;
  }
}
