#pragma once

#include <string>
#include <vector>

namespace stereovo {

// The images of one camera folder: files ending in .png, .jpg, .jpeg, .pgm or .ppm (any case;
// other files are ignored), all with one extension, sorted by name. With `numbered` they must be
// named 0, 1, 2, ... (leading zeros allowed, as in KITTI's 000000.png). Throws InputError naming
// the folder or file: missing, empty, mixed extensions, a gap in the numbering.
std::vector<std::string> ListImageFolder(const std::string& folder, bool numbered);

// True for the image extensions above (given in lower case, with the dot).
bool IsImageExtension(const std::string& lower_extension);
std::string LowerExtension(const std::string& name);

}  // namespace stereovo
