// Checksums that tie a calibration to the exact files it was solved from.
#pragma once

#include <string>

namespace eocal::io {

/// The SHA-256 of the file at `path`, as 64 lowercase hexadecimal digits
/// (OpenSSL's EVP interface). Throws InputError when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace eocal::io
