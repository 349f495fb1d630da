#pragma once
// One output discipline for every subcommand: the output folder is made and checked before any
// work starts; a run's files are staged under temporary names in the same folder and renamed over
// their own names together once the run has written them all (commit), so that a run that fails
// part-way leaves the previous complete set as it was, and a reader never sees half a file; the
// files a run wrote are listed (the manifest), and an earlier run's outputs that it did not write
// are removed at the commit, so that a folder never holds one run's summary beside another's
// profiles.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gwflow {

// An output that cannot be made or written: the message names the path and the reason.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OutputDir {
 public:
  // Makes `path` and its parents where they are missing and checks that it is a directory this
  // process can create files in (by creating and removing a probe). Throws OutputError.
  explicit OutputDir(std::filesystem::path path);
  OutputDir(OutputDir&&) noexcept;
  OutputDir& operator=(OutputDir&&) = delete;
  OutputDir(const OutputDir&) = delete;
  // Removes what is staged and not committed: a run that stops part-way leaves nothing of its own,
  // nor the folders made for it where they are still empty (a refused input leaves no folder).
  ~OutputDir();

  const std::filesystem::path& path() const { return path_; }
  // Where `name` is to be read now: its staged copy where this run has written it, else the folder's.
  std::string file(const std::string& name) const;

  // Stages `name`: `write` is called with a temporary path in the folder. Where it throws, the
  // temporary is removed and OutputError says which file and why; `name` itself is untouched.
  void write(const std::string& name, const std::function<void(const std::string& path)>& write);

  // Stages `name` to be written as the run goes (a history): its temporary path, which the caller
  // writes and closes before commit().
  std::string stage(const std::string& name);

  // Renames every staged file over its name, then removes each of `outputs` that this run did not
  // write (an earlier run's). Throws OutputError where a rename fails.
  void commit(const std::vector<std::string>& outputs = {});

  // Keeps the folders made for this run whatever happens: for a run that writes into them by
  // other means (a LIGGGHTS run, the OpenFOAM case, the sweep's per-rank files).
  void keep() { made_.clear(); }

  // What this run wrote (staged or committed), in the order written: the manifest.
  const std::vector<std::string>& written() const { return written_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> written_;
  std::map<std::string, std::filesystem::path> staged_;
  std::vector<std::filesystem::path> made_;  // the folders the constructor made, deepest first
};

// The folder made and checked before any work, or nullopt with "error: <why>" said on stderr
// (the caller exits 2).
std::optional<OutputDir> prepare_output_dir(const std::filesystem::path& path);

// Stages `text` as the file `name` of the folder (a summary, a table).
void write_text(OutputDir& folder, const std::string& name, const std::string& text);

// Stages a figure drawn by one of tools/' scripts as the file `name`: `arguments` gets the
// temporary path to draw to. A figure is optional: where it cannot be drawn the run says so on
// stderr and goes on (false), and the commit removes an earlier run's figure of that name.
bool write_plot(OutputDir& folder, const std::string& name, const std::string& script,
                const std::function<std::vector<std::string>(const std::string& path)>& arguments);

}  // namespace gwflow
