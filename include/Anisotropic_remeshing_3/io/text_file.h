// Anisotropic_remeshing_3 — writing a text file (an SVG picture, a JSON
// report, a side file) atomically: through a temporary file renamed onto the
// target (io/atomic_file.h), as every output of the library.
#ifndef ANISOTROPIC_REMESHING_3_IO_TEXT_FILE_H
#define ANISOTROPIC_REMESHING_3_IO_TEXT_FILE_H

#include <Anisotropic_remeshing_3/io/atomic_file.h>

#include <string>

namespace Anisotropic_remeshing_3 {

/// Writes `text` to `path` through a temporary file renamed onto it, so a
/// reader never sees half a file and a failed write leaves the old one.
inline void write_text_file(const std::string& path, const std::string& text) {
  io::Atomic_output_file out(path);
  out.put(text);
  out.commit();
}

}  // namespace Anisotropic_remeshing_3

#endif
