// ganglion/kernels/circuit/run_folder.h — the names a run writes inside its run folder (docs/reliability.md).
//
// Contract
//   normal_run_file(name)   `name` as a path inside the run folder, lexically normal ("./sub/./b.csv" →
//                           "sub/b.csv"); std::nullopt when it is empty, absolute, has a ".." part, or names
//                           a folder (".", "a/").
//   file_name_part(text)    `text` made into one safe file-name component: every character other than
//                           A–Z a–z 0–9 . _ - + becomes '_', and so does a leading '.', so a group named
//                           "../../escape" or "/abs" gives "_.._.._escape" or "_abs", never a path.
//   RunFolderNames::claim(file, owner, sidecar)
//                           records that `owner` writes `file` (normal), and `file.json` too when `sidecar`;
//                           its parent folders are claimed as folders. Returns the earlier claim it collides
//                           with ("recorders[0].file 'a.csv'", "recorders[2].file's sidecar 'b.csv.json'"),
//                           or std::nullopt. Names are compared without ASCII case (a run
//                           folder may live on a case-insensitive file system), and a file collides with a
//                           folder of the same name.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace ganglion::circuit {

std::optional<std::string> normal_run_file(std::string_view name);
std::string file_name_part(std::string_view text);

class RunFolderNames {
 public:
  std::optional<std::string> claim(const std::string& file, const std::string& owner, bool sidecar);

 private:
  struct Claim {
    std::string owner;  // who claimed it and the name, for messages
    bool folder = false;
  };
  std::optional<std::string> claim_one(const std::string& name, const std::string& owner, bool folder);
  std::map<std::string, Claim> claims_;  // by case-folded name
};

}  // namespace ganglion::circuit
