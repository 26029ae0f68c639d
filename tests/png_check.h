/* png_check.h - an independent reader of the PNG files phong_write_png
 * makes, for the tests: every chunk's CRC-32 (computed bit by bit here),
 * the IHDR (8 bits, RGB or RGBA, no interlace), the zlib header, stored
 * deflate blocks with their LEN/NLEN, the Adler-32 of the inflated rows,
 * filter byte 0 on every row. Fails the test on anything else. Written from
 * the PNG and zlib specifications; shares no code with phong.h. */
#ifndef PHONG_TEST_PNG_CHECK_H
#define PHONG_TEST_PNG_CHECK_H

#include "test_util.h"

static unsigned long png_check_be32(const unsigned char *p) {
    return ((unsigned long)p[0] << 24) | ((unsigned long)p[1] << 16) | ((unsigned long)p[2] << 8) |
           (unsigned long)p[3];
}

/* CRC-32 of PNG, bit by bit: reflected polynomial 0xEDB88320, init and final xor ~0. */
static unsigned long png_check_crc(const unsigned char *p, size_t n) {
    unsigned long c = 0xFFFFFFFFul;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xEDB88320ul & (0ul - (c & 1ul)));
    }
    return c ^ 0xFFFFFFFFul;
}

/* The whole file at path, malloc'd, its size in *n. */
static unsigned char *png_check_file(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long size;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    size = ftell(f);
    assert_true(size > 0);
    rewind(f);
    buf = (unsigned char *)malloc((size_t)size);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)size, f), (size_t)size);
    fclose(f);
    *n = (size_t)size;
    return buf;
}

/* The chunks: IHDR into *w, *h, *ch (3 or 4), the IDAT data joined into a
 * malloc'd zlib stream (its size in *zn). */
static unsigned char *png_check_chunks(const unsigned char *file, size_t size, int *w, int *h,
                                       int *ch, size_t *zn) {
    unsigned char *z = NULL;
    size_t pos = 8;
    int last = 0;
    assert_true(size >= 8);
    assert_memory_equal(file, "\x89PNG\r\n\x1a\n", 8);
    *w = *h = *ch = 0;
    *zn = 0;
    while (pos + 12 <= size && !last) {
        unsigned long len = png_check_be32(file + pos);
        assert_true(pos + 12 + len <= size);
        assert_int_equal(png_check_crc(file + pos + 4, 4 + len),
                         png_check_be32(file + pos + 8 + len));
        if (memcmp(file + pos + 4, "IHDR", 4) == 0) {
            const unsigned char *d = file + pos + 8;
            assert_int_equal(len, 13);
            *w = (int)png_check_be32(d);
            *h = (int)png_check_be32(d + 4);
            assert_int_equal(d[8], 8);           /* bit depth */
            assert_true(d[9] == 2 || d[9] == 6); /* RGB or RGBA */
            *ch = d[9] == 6 ? 4 : 3;
            assert_memory_equal(d + 10, "\x00\x00\x00", 3); /* deflate, filter 0, no interlace */
        } else if (memcmp(file + pos + 4, "IDAT", 4) == 0) {
            z = (unsigned char *)realloc(z, *zn + len + 1);
            assert_non_null(z);
            memcpy(z + *zn, file + pos + 8, len);
            *zn += len;
        } else if (memcmp(file + pos + 4, "IEND", 4) == 0) {
            assert_int_equal(len, 0);
            last = 1;
        }
        pos += 12 + len;
    }
    assert_true(last && pos == size && *w > 0 && *h > 0 && z != NULL);
    return z;
}

/* Reads the PNG at path into a malloc'd w*h*ch array, top row first. */
static unsigned char *png_check_read(const char *path, int *w, int *h, int *ch) {
    size_t size, zn, zpos = 2, rn = 0, rcap, pos, row;
    unsigned char *file = png_check_file(path, &size), *z, *raw, *px;
    unsigned long a = 1, b = 0;
    int y, last;
    z = png_check_chunks(file, size, w, h, ch, &zn);
    free(file);
    /* zlib: CMF 0x78 (deflate, 32K window), FCHECK makes CMF*256+FLG a multiple of 31 */
    assert_true(zn >= 6 && z[0] == 0x78 && (z[0] * 256 + z[1]) % 31 == 0 && !(z[1] & 0x20));
    row = 1u + (size_t)*ch * (size_t)*w;
    rcap = (size_t)*h * row;
    raw = (unsigned char *)malloc(rcap);
    assert_non_null(raw);
    for (last = 0; !last;) {
        unsigned long n, nn;
        assert_true(zpos + 5 <= zn);
        assert_int_equal(z[zpos] & 0x06, 0); /* BTYPE 00: stored */
        last = z[zpos] & 1;
        n = z[zpos + 1] | ((unsigned long)z[zpos + 2] << 8);
        nn = z[zpos + 3] | ((unsigned long)z[zpos + 4] << 8);
        assert_int_equal(n ^ 0xFFFFul, nn);
        zpos += 5;
        assert_true(zpos + n <= zn && rn + n <= rcap);
        memcpy(raw + rn, z + zpos, n);
        rn += n;
        zpos += n;
    }
    assert_int_equal(rn, rcap);
    for (pos = 0; pos < rn; pos++) {
        a = (a + raw[pos]) % 65521ul;
        b = (b + a) % 65521ul;
    }
    assert_true(zpos + 4 == zn);
    assert_int_equal(png_check_be32(z + zpos), (b << 16) | a);
    free(z);
    px = (unsigned char *)malloc(rcap);
    assert_non_null(px);
    for (y = 0; y < *h; y++) {
        assert_int_equal(raw[(size_t)y * row], 0); /* filter type 0 */
        memcpy(px + (size_t)y * (row - 1), raw + (size_t)y * row + 1, row - 1);
    }
    free(raw);
    return px;
}

#endif
