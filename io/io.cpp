// hexweb::io library anchor: the version string of the file formats this build writes.
namespace hexweb::io {
extern const char* const kWebFormat;
const char* const kWebFormat = "hexweb-web/1";
}  // namespace hexweb::io
