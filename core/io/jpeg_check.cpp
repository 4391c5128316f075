#include "core/io/jpeg_check.h"

#include <csetjmp>
#include <cstdio>
#include <vector>

#include <jpeglib.h>

namespace heft {

namespace {

struct Reporter {
    jpeg_error_mgr base;  // first: libjpeg hands back a pointer to it
    std::jmp_buf fatal;
    std::string firstMessage;
};

std::string messageOf(j_common_ptr info) {
    char text[JMSG_LENGTH_MAX] = {};
    info->err->format_message(info, text);
    return text;
}

void onFatal(j_common_ptr info) {
    auto* r = reinterpret_cast<Reporter*>(info->err);
    if (r->firstMessage.empty()) r->firstMessage = messageOf(info);
    std::longjmp(r->fatal, 1);
}

// Level -1 is a warning (corrupt data, premature end); higher levels are trace messages.
void onMessage(j_common_ptr info, int level) {
    auto* r = reinterpret_cast<Reporter*>(info->err);
    if (level < 0 && r->firstMessage.empty()) r->firstMessage = messageOf(info);
}

}  // namespace

bool looksLikeJpeg(const unsigned char* bytes, size_t size) {
    return size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

std::string jpegDamage(const unsigned char* bytes, size_t size) {
    jpeg_decompress_struct info {};
    Reporter reporter {};
    info.err = jpeg_std_error(&reporter.base);
    reporter.base.error_exit = onFatal;
    reporter.base.emit_message = onMessage;
    std::vector<unsigned char> row;
    if (setjmp(reporter.fatal)) {  // no C++ object with a destructor is created after this point
        jpeg_destroy_decompress(&info);
        return reporter.firstMessage.empty() ? std::string("not a decodable JPEG") : reporter.firstMessage;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes, static_cast<unsigned long>(size));
    jpeg_read_header(&info, TRUE);
    info.scale_num = 1;
    info.scale_denom = 8;
    info.dct_method = JDCT_IFAST;
    jpeg_start_decompress(&info);
    row.resize(size_t(info.output_width) * size_t(info.output_components));
    JSAMPROW rows[1] = {row.data()};
    while (info.output_scanline < info.output_height) jpeg_read_scanlines(&info, rows, 1);
    jpeg_finish_decompress(&info);  // reads to the end marker: a file cut short is noticed here
    jpeg_destroy_decompress(&info);
    return reporter.firstMessage;
}

}  // namespace heft
