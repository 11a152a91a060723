#pragma once
/// Output files written safely: checked before any work is done, written to
/// temporaries beside their targets, and renamed over the targets only once
/// every output of a command is complete, so a failure leaves no partial,
/// mixed or stale file behind.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

/// Before the work: `path`'s folder exists, is a directory and is writable,
/// and `path` is not a directory (nor another non-regular file). InputError
/// naming `field` ("-o", "--stats") otherwise.
void check_output_path(const std::string& path, const std::string& field);

/// The temporary a target is staged under: ".<name>.tmp-<pid>" in its folder
/// (hidden, and on the same file system, so the rename is atomic).
[[nodiscard]] std::string staging_path(const std::string& target);

/// The files of one command, all or nothing. Each stage_* call writes its
/// file to the staging path and fsyncs it; commit() renames them all over
/// their targets. Destroyed without commit() (a write failed, or anything
/// else threw), it removes every temporary: the targets keep whatever they
/// held before.
class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();

  /// Calls `write(temporary)` to produce `target`'s content. Throws what
  /// `write` throws (the temporary is removed), std::runtime_error naming
  /// `target` when it cannot be synced, std::invalid_argument for a target
  /// already staged.
  void stage(const std::string& target, const std::function<void(const std::string& temporary)>& write);
  /// Stages a text file (the stats JSON).
  void stage_text(const std::string& target, std::string_view text);

  /// Renames every temporary over its target, then syncs the folders. A
  /// rename is atomic, so each target is either its old file or its new one;
  /// targets are checked first so that a late failure is unlikely (if one
  /// rename still fails, the outputs before it are already in place and the
  /// rest are removed).
  void commit();
  /// Removes the temporaries now.
  void discard() noexcept;

 private:
  struct Entry {
    std::string target, temporary;
  };
  std::vector<Entry> entries_;
};

}  // namespace tessera
