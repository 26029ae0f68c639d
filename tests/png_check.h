/* png_check.h - an independent reader of the PNG files phong_write_png
 * makes, for the tests: every chunk's CRC-32 (computed bit by bit here),
 * the IHDR (8 bits, RGB or RGBA, no interlace), the zlib header, the
 * deflate stream inflated (stored, fixed and dynamic Huffman blocks, RFC
 * 1951), the Adler-32 of the inflated rows, and each row's filter undone
 * (none, sub, up, average, Paeth). Fails the test on anything else. Written
 * from the PNG, zlib and deflate specifications; shares no code with phong.h. */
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

/* Deflate's bits, least significant first. */
typedef struct png_check_bits {
    const unsigned char *p;
    size_t n, pos;
    unsigned long acc;
    int have;
} png_check_bits;

static unsigned long png_check_take(png_check_bits *s, int n) {
    unsigned long v;
    while (s->have < n) {
        assert_true(s->pos < s->n); /* the stream ends inside a block */
        s->acc |= (unsigned long)s->p[s->pos++] << s->have;
        s->have += 8;
    }
    v = s->acc & ((1ul << n) - 1ul);
    s->acc >>= n;
    s->have -= n;
    return v;
}

/* A canonical Huffman code: how many codes of each length, and the symbols
 * in code order (shorter codes first, then by symbol). */
typedef struct png_check_code {
    int count[16];
    int symbol[320];
} png_check_code;

static void png_check_code_of(png_check_code *c, const unsigned char *len, int n) {
    int first[16], k, left = 1;
    memset(c->count, 0, sizeof c->count);
    for (k = 0; k < n; k++)
        c->count[len[k]]++;
    for (k = 1; k < 16; k++) { /* no length over-subscribed */
        left = 2 * left - c->count[k];
        assert_true(left >= 0);
    }
    first[1] = 0;
    for (k = 1; k < 15; k++)
        first[k + 1] = first[k] + c->count[k];
    for (k = 0; k < n; k++)
        if (len[k])
            c->symbol[first[len[k]]++] = k;
}

/* The next symbol: the code's bits come most significant first. */
static int png_check_symbol(png_check_bits *s, const png_check_code *c) {
    long code = 0, first = 0, index = 0;
    int k;
    for (k = 1; k < 16; k++) {
        code |= (long)png_check_take(s, 1);
        if (code - first < c->count[k])
            return c->symbol[index + code - first];
        index += c->count[k];
        first = (first + c->count[k]) << 1;
        code <<= 1;
    }
    fail_msg("no code matches the bits");
    return -1;
}

/* The lengths of a dynamic block's two codes, read through its code-length code. */
static void png_check_dynamic(png_check_bits *s, png_check_code *lit, png_check_code *dist) {
    static const int order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    unsigned char len[320], cl[19];
    png_check_code clc;
    int nlit = (int)png_check_take(s, 5) + 257, ndist = (int)png_check_take(s, 5) + 1;
    int ncl = (int)png_check_take(s, 4) + 4, k = 0;
    assert_true(nlit <= 286 && ndist <= 30);
    memset(cl, 0, sizeof cl);
    for (k = 0; k < ncl; k++)
        cl[order[k]] = (unsigned char)png_check_take(s, 3);
    png_check_code_of(&clc, cl, 19);
    for (k = 0; k < nlit + ndist;) {
        int sym = png_check_symbol(s, &clc), rep = 0;
        unsigned char v = 0;
        if (sym < 16) {
            len[k++] = (unsigned char)sym;
            continue;
        }
        if (sym == 16) {
            assert_true(k > 0);
            v = len[k - 1];
            rep = 3 + (int)png_check_take(s, 2);
        } else if (sym == 17) {
            rep = 3 + (int)png_check_take(s, 3);
        } else {
            rep = 11 + (int)png_check_take(s, 7);
        }
        assert_true(k + rep <= nlit + ndist);
        while (rep--)
            len[k++] = v;
    }
    assert_true(len[256] > 0); /* an end-of-block code */
    png_check_code_of(lit, len, nlit);
    png_check_code_of(dist, len + nlit, ndist);
}

/* Inflates the deflate stream [z, z + zn) into out (cap bytes, every one
 * of them expected); returns the bytes of z it read. */
static size_t png_check_inflate(const unsigned char *z, size_t zn, unsigned char *out, size_t cap) {
    static const int lbase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                  31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const int lextra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                   2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const int dbase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                  33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                  1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const int dextra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                   6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    png_check_bits s;
    size_t o = 0;
    int last = 0;
    memset(&s, 0, sizeof s);
    s.p = z;
    s.n = zn;
    while (!last) {
        int type;
        png_check_code lit, dist;
        last = (int)png_check_take(&s, 1);
        type = (int)png_check_take(&s, 2);
        assert_true(type != 3);
        if (type == 0) { /* stored: from the next byte, LEN and its complement */
            unsigned long n, nn;
            s.acc = 0;
            s.have = 0;
            assert_true(s.pos + 4 <= s.n);
            n = s.p[s.pos] | ((unsigned long)s.p[s.pos + 1] << 8);
            nn = s.p[s.pos + 2] | ((unsigned long)s.p[s.pos + 3] << 8);
            assert_int_equal(n ^ 0xFFFFul, nn);
            s.pos += 4;
            assert_true(s.pos + n <= s.n && o + n <= cap);
            memcpy(out + o, s.p + s.pos, n);
            s.pos += n;
            o += n;
            continue;
        }
        if (type == 1) { /* the fixed codes */
            unsigned char len[320];
            int k;
            for (k = 0; k < 288; k++)
                len[k] = (unsigned char)(k < 144 ? 8 : k < 256 ? 9 : k < 280 ? 7 : 8);
            png_check_code_of(&lit, len, 288);
            for (k = 0; k < 30; k++)
                len[k] = 5;
            png_check_code_of(&dist, len, 30);
        } else {
            png_check_dynamic(&s, &lit, &dist);
        }
        for (;;) {
            int sym = png_check_symbol(&s, &lit), n, d, ds;
            if (sym < 256) {
                assert_true(o < cap);
                out[o++] = (unsigned char)sym;
                continue;
            }
            if (sym == 256)
                break;
            assert_true(sym <= 285);
            n = lbase[sym - 257] + (int)png_check_take(&s, lextra[sym - 257]);
            ds = png_check_symbol(&s, &dist);
            assert_true(ds < 30);
            d = dbase[ds] + (int)png_check_take(&s, dextra[ds]);
            assert_true((size_t)d <= o && o + (size_t)n <= cap);
            for (; n > 0; n--, o++)
                out[o] = out[o - (size_t)d];
        }
    }
    assert_int_equal(o, cap);
    return s.pos;
}

/* a + b - c's nearest of a, b, c (ties in that order): PNG's Paeth predictor. */
static int png_check_paeth(int a, int b, int c) {
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/* Reads the PNG at path into a malloc'd w*h*ch array, top row first. */
static unsigned char *png_check_read(const char *path, int *w, int *h, int *ch) {
    size_t size, zn, zpos, rcap, pos, row, x;
    unsigned char *file = png_check_file(path, &size), *z, *raw, *px;
    unsigned long a = 1, b = 0;
    int y;
    z = png_check_chunks(file, size, w, h, ch, &zn);
    free(file);
    /* zlib: CMF 0x78 (deflate, 32K window), FCHECK makes CMF*256+FLG a multiple of 31 */
    assert_true(zn >= 6 && z[0] == 0x78 && (z[0] * 256 + z[1]) % 31 == 0 && !(z[1] & 0x20));
    row = 1u + (size_t)*ch * (size_t)*w;
    rcap = (size_t)*h * row;
    raw = (unsigned char *)malloc(rcap);
    assert_non_null(raw);
    zpos = 2 + png_check_inflate(z + 2, zn - 2, raw, rcap);
    for (pos = 0; pos < rcap; pos++) {
        a = (a + raw[pos]) % 65521ul;
        b = (b + a) % 65521ul;
    }
    assert_true(zpos + 4 == zn);
    assert_int_equal(png_check_be32(z + zpos), (b << 16) | a);
    free(z);
    px = (unsigned char *)malloc(rcap);
    assert_non_null(px);
    for (y = 0; y < *h; y++) { /* each row's filter undone, against the row above */
        const unsigned char *f = raw + (size_t)y * row + 1;
        unsigned char *cur = px + (size_t)y * (row - 1);
        const unsigned char *up = y > 0 ? cur - (row - 1) : NULL;
        const size_t bpp = (size_t)*ch;
        int type = raw[(size_t)y * row];
        assert_true(type <= 4);
        for (x = 0; x < row - 1; x++) {
            int l = x >= bpp ? cur[x - bpp] : 0, u = up ? up[x] : 0;
            int ul = up && x >= bpp ? up[x - bpp] : 0;
            int pred = type == 0   ? 0
                       : type == 1 ? l
                       : type == 2 ? u
                       : type == 3 ? (l + u) / 2
                                   : png_check_paeth(l, u, ul);
            cur[x] = (unsigned char)(f[x] + pred);
        }
    }
    free(raw);
    return px;
}

#endif
