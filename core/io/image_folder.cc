#include "core/io/image_folder.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

std::string LowerExtension(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool IsImageExtension(const std::string& ext) {
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm";
}

std::vector<std::string> ListImageFolder(const std::string& folder_name, bool numbered) {
  const fs::path folder(folder_name);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) ThrowInputError(folder.string(), 0, "missing image folder");
  std::vector<std::string> names;
  std::map<std::string, int> extensions;  // lower-case extension: number of files
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = LowerExtension(name);
    std::error_code file_ec;
    if (entry.is_regular_file(file_ec) && IsImageExtension(ext)) {
      names.push_back(name);
      ++extensions[ext];
    }
  }
  if (ec) ThrowInputError(folder.string(), 0, "cannot list folder: " + ec.message());
  if (names.empty()) ThrowInputError(folder.string(), 0, "no images in folder");
  if (extensions.size() > 1) {
    std::string found;
    for (const auto& [ext, count] : extensions) {
      found += (found.empty() ? "" : ", ") + ext + ": " + std::to_string(count) +
               (count == 1 ? " file" : " files");
    }
    ThrowInputError(
        folder.string(), 0,
        "images with different extensions (" + found + "); a camera folder must hold one kind");
  }
  std::sort(names.begin(), names.end());
  std::vector<std::string> paths;
  paths.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    if (numbered) {
      const std::string stem = fs::path(names[i]).stem().string();
      const bool numeric = !stem.empty() && std::all_of(stem.begin(), stem.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c)) != 0;
      });
      // More than 9 digits cannot be a frame index here (and std::stol would throw
      // out_of_range).
      if (!numeric || stem.size() - std::min(stem.find_first_not_of('0'), stem.size()) > 9) {
        ThrowInputError((folder / names[i]).string(), 0, "image name is not a frame number");
      }
      const long number = std::stol(stem);
      if (number != static_cast<long>(i)) {
        ThrowInputError(folder.string(), 0,
                        "gap in the frame numbering: expected frame " + std::to_string(i) +
                            ", found " + names[i]);
      }
    }
    paths.push_back((folder / names[i]).string());
  }
  return paths;
}

}  // namespace stereovo
