/* png_write.h - a small PNG writer for the example programs (not part of
 * phong.h): 8-bit RGB, no interlace, every row with filter 0, the zlib
 * stream made of stored (uncompressed) deflate blocks. Files are about the
 * size of a PPM; any PNG reader opens them. CRC-32 (ISO 3309, as PNG
 * specifies) guards each chunk and Adler-32 the zlib stream.
 *
 *   int png_write_rgb(const char *path, const unsigned char *pixels, int width,
 *                     int height, int channels);
 *
 * pixels: width * height pixels of `channels` bytes (3: RGB, 4: RGBA whose
 * alpha is dropped), top row first. The file is made in memory and written
 * by phong_write_bytes, with the guarantees of phong.h's PPM writer (an
 * exclusive temporary, links followed, devices and FIFOs written in place,
 * nothing else touched, nothing left on failure). Returns 0 on success, -1
 * on failure (errno EINVAL, ENOMEM or EIO). Include phong.h first; a header
 * of static functions. */
#ifndef PHONG_EXAMPLE_PNG_WRITE_H
#define PHONG_EXAMPLE_PNG_WRITE_H

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "phong.h" /* phong_write_bytes */

/* CRC-32, reflected polynomial 0xEDB88320, one table built per file. */
typedef struct png__crc {
    unsigned long table[256];
} png__crc;

static void png__crc_init(png__crc *c) {
    unsigned long n, k, v;
    for (n = 0; n < 256; n++) {
        v = n;
        for (k = 0; k < 8; k++)
            v = (v & 1u) ? 0xEDB88320ul ^ (v >> 1) : v >> 1;
        c->table[n] = v;
    }
}

static unsigned long png__crc_update(const png__crc *c, unsigned long crc, const unsigned char *p,
                                     size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        crc = c->table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return crc;
}

/* Writes bytes into the current chunk: to the file's memory (sized up
 * front, exactly), and into its CRC. */
typedef struct png__out {
    unsigned char *buf;
    size_t n, cap;
    png__crc crc;
    unsigned long chunk_crc;
    unsigned long adler_a, adler_b; /* Adler-32 of the uncompressed data */
    int ok;
} png__out;

static void png__raw(png__out *o, const unsigned char *p, size_t n) {
    if (n > o->cap - o->n) {
        o->ok = 0;
        return;
    }
    memcpy(o->buf + o->n, p, n);
    o->n += n;
}

static void png__put(png__out *o, const unsigned char *p, size_t n) {
    png__raw(o, p, n);
    o->chunk_crc = png__crc_update(&o->crc, o->chunk_crc, p, n);
}

static void png__be32(unsigned char *b, unsigned long v) {
    b[0] = (unsigned char)(v >> 24);
    b[1] = (unsigned char)(v >> 16);
    b[2] = (unsigned char)(v >> 8);
    b[3] = (unsigned char)v;
}

/* Chunk: length, then type and data under the CRC, then the CRC. */
static void png__chunk_begin(png__out *o, const char *type, unsigned long length) {
    unsigned char b[4];
    png__be32(b, length);
    png__raw(o, b, 4);
    o->chunk_crc = 0xFFFFFFFFul;
    png__put(o, (const unsigned char *)type, 4);
}

static void png__chunk_end(png__out *o) {
    unsigned char b[4];
    png__be32(b, o->chunk_crc ^ 0xFFFFFFFFul);
    png__raw(o, b, 4);
}

/* Uncompressed data: into the stream and into the Adler-32 sums (mod 65521;
 * 5552 bytes is the most that cannot overflow 32 bits between reductions). */
static void png__data(png__out *o, const unsigned char *p, size_t n) {
    size_t i = 0;
    png__put(o, p, n);
    while (i < n) {
        size_t end = i + 5552 < n ? i + 5552 : n;
        for (; i < end; i++) {
            o->adler_a += p[i];
            o->adler_b += o->adler_a;
        }
        o->adler_a %= 65521ul;
        o->adler_b %= 65521ul;
    }
}

#define PNG__BLOCK 65535ul /* the largest stored deflate block */

/* The IDAT payload: zlib header, the rows (filter byte 0, then RGB) cut into
 * stored blocks, Adler-32. */
static void png__idat(png__out *o, const unsigned char *pixels, int w, int h, int channels,
                      unsigned char *row) {
    unsigned long raw = (unsigned long)h * (1ul + 3ul * (unsigned long)w), left = raw, block = 0;
    unsigned long nblocks = raw ? (raw + PNG__BLOCK - 1) / PNG__BLOCK : 1;
    size_t row_bytes = 1u + 3u * (size_t)w, pos = row_bytes;
    static const unsigned char zhead[2] = {0x78, 0x01}; /* deflate, 32K window, no dict */
    unsigned char b[5];
    int y = -1, x;
    png__chunk_begin(o, "IDAT", 2ul + 5ul * nblocks + raw + 4ul);
    png__put(o, zhead, 2);
    o->adler_a = 1;
    o->adler_b = 0;
    while (left > 0) {
        unsigned long take;
        if (block == 0) { /* a block header: BFINAL, BTYPE 00, LEN, ~LEN */
            block = left < PNG__BLOCK ? left : PNG__BLOCK;
            b[0] = (unsigned char)(block == left);
            b[1] = (unsigned char)(block & 0xFFu);
            b[2] = (unsigned char)(block >> 8);
            b[3] = (unsigned char)(~block & 0xFFu);
            b[4] = (unsigned char)((~block >> 8) & 0xFFu);
            png__put(o, b, 5);
        }
        if (pos == row_bytes) { /* the next row, filter type 0 */
            const unsigned char *src = pixels + (size_t)++y * (size_t)w * (size_t)channels;
            row[0] = 0;
            for (x = 0; x < w; x++)
                memcpy(row + 1 + 3 * x, src + (size_t)x * (size_t)channels, 3);
            pos = 0;
        }
        take = (unsigned long)(row_bytes - pos);
        if (take > block)
            take = block;
        png__data(o, row + pos, take);
        pos += take;
        block -= take;
        left -= take;
    }
    png__be32(b, (o->adler_b << 16) | o->adler_a);
    png__put(o, b, 4);
    png__chunk_end(o);
}

static int png_write_rgb(const char *path, const unsigned char *pixels, int width, int height,
                         int channels) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    unsigned char ihdr[13];
    unsigned long raw;
    png__out o;
    unsigned char *row;
    phong_error e;
    /* Keeps the IDAT length (about 3 w h bytes) far below PNG's 2^31 limit. */
    if (!pixels || width < 1 || height < 1 || width > 16384 || height > 16384 ||
        (channels != 3 && channels != 4)) {
        errno = EINVAL;
        return -1;
    }
    raw = (unsigned long)height * (1ul + 3ul * (unsigned long)width);
    memset(&o, 0, sizeof o);
    /* signature, IHDR, IDAT (zlib head, block heads, rows, Adler-32), IEND */
    o.cap = 8u + 25u + 12u + 2u + 5u * ((raw + PNG__BLOCK - 1) / PNG__BLOCK) + raw + 4u + 12u;
    o.buf = (unsigned char *)malloc(o.cap);
    row = (unsigned char *)malloc(1u + 3u * (size_t)width);
    if (!o.buf || !row) {
        free(o.buf);
        free(row);
        errno = ENOMEM;
        return -1;
    }
    o.ok = 1;
    png__crc_init(&o.crc);
    png__raw(&o, sig, 8);
    png__be32(ihdr, (unsigned long)width);
    png__be32(ihdr + 4, (unsigned long)height);
    ihdr[8] = 8;  /* bit depth */
    ihdr[9] = 2;  /* colour type: truecolour RGB */
    ihdr[10] = 0; /* deflate */
    ihdr[11] = 0; /* adaptive filtering (every row uses filter 0) */
    ihdr[12] = 0; /* no interlace */
    png__chunk_begin(&o, "IHDR", 13);
    png__put(&o, ihdr, 13);
    png__chunk_end(&o);
    png__idat(&o, pixels, width, height, channels, row);
    png__chunk_begin(&o, "IEND", 0);
    png__chunk_end(&o);
    free(row);
    e = o.ok && o.n == o.cap ? phong_write_bytes(path, o.buf, o.n) : PHONG_ERROR_IO;
    free(o.buf);
    if (e != PHONG_OK) {
        errno = e == PHONG_ERROR_OUT_OF_MEMORY ? ENOMEM : e == PHONG_ERROR_IO ? EIO : EINVAL;
        return -1;
    }
    return 0;
}

#endif
