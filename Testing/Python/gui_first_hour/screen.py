"""Screenshots of the whole X screen, with the standard library only: reads what
`xwd -root` writes (a TrueColor ZPixmap of 24 or 32 bits a pixel), writes and reads
8-bit RGB PNGs, crops, and parses `xwininfo -root -tree` into the top-level windows."""
import re
import struct
import zlib


class Image:
    """Packed RGB rows: pixel (x, y) is data[3 * (y * width + x):][:3]."""

    def __init__(self, width, height, data):
        self.width, self.height, self.data = width, height, bytes(data)
        assert len(self.data) == 3 * width * height

    def pixel(self, x, y):
        i = 3 * (y * self.width + x)
        return tuple(self.data[i:i + 3])

    def crop(self, x, y, width, height):
        x0, y0 = max(0, x), max(0, y)
        x1, y1 = min(self.width, x + width), min(self.height, y + height)
        rows = [self.data[3 * (row * self.width + x0):3 * (row * self.width + x1)] for row in range(y0, y1)]
        return Image(x1 - x0, y1 - y0, b"".join(rows))

    def row(self, y):
        return self.data[3 * y * self.width:3 * (y + 1) * self.width]


def _shift(mask):
    shift = 0
    while mask and not mask & 1:
        mask >>= 1
        shift += 1
    return shift


def read_xwd(path):
    """The screen `xwd -root -out path` wrote, as an Image."""
    with open(path, "rb") as f:
        data = f.read()
    fields = struct.unpack(">25I", data[:100])
    (header_size, version, pixmap_format, depth, width, height, _xoffset, byte_order, _unit,
     _bit_order, _pad, bits_per_pixel, bytes_per_line, visual_class, red_mask, green_mask,
     blue_mask, _bits_per_rgb, _entries, ncolors) = fields[:20]
    if version != 7 or pixmap_format != 2 or bits_per_pixel not in (24, 32) or visual_class not in (4, 5):
        raise ValueError(f"{path}: not a 24/32-bit TrueColor ZPixmap XWD (version {version}, "
                         f"format {pixmap_format}, {bits_per_pixel} bits, class {visual_class})")
    offset = header_size + 12 * ncolors
    step = bits_per_pixel // 8
    # The byte of each channel inside a pixel, from its mask and the file's byte order.
    positions = []
    for mask in (red_mask, green_mask, blue_mask):
        byte = _shift(mask) // 8
        positions.append(byte if byte_order == 0 else step - 1 - byte)
    out = bytearray(3 * width * height)
    for y in range(height):
        line = data[offset + y * bytes_per_line:offset + y * bytes_per_line + width * step]
        base = 3 * y * width
        for channel, position in enumerate(positions):
            out[base + channel:base + 3 * width:3] = line[position::step]
    return Image(width, height, out)


def write_png(image, path):
    """An 8-bit RGB PNG, each row filtered by "up" (GUI pictures compress well so)."""
    stride = 3 * image.width
    raw = bytearray()
    previous = bytes(stride)
    for y in range(image.height):
        row = image.row(y)
        raw.append(2)
        raw += bytes((a - b) & 255 for a, b in zip(row, previous))
        previous = row

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", image.width, image.height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(bytes(raw), 9)))
        f.write(chunk(b"IEND", b""))


def read_png(path):
    """An 8-bit RGB or RGBA PNG (no interlacing) as an Image (alpha dropped)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path} is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError(f"{path}: only 8-bit RGB/RGBA, not interlaced, is read here")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    out, previous, i = bytearray(), bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = previous[x], previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        if channels == 3:
            out += line
        else:
            rgb = bytearray(3 * width)
            for channel in range(3):
                rgb[channel::3] = line[channel::4]
            out += rgb
        previous = line
    return Image(width, height, out)


WINDOW = re.compile(r'^\s*(0x[0-9a-f]+) (?:"(.*)"|\(has no name\)):.*?\s(\d+)x(\d+)\+(-?\d+)\+(-?\d+)\s+\+(-?\d+)\+(-?\d+)\s*$')


def top_level_windows(tree):
    """The root's children in `xwininfo -root -tree` output: [{id, name, width, height, x, y}],
    x and y absolute. Only the first level of the tree (the top-level windows)."""
    windows, depth = [], None
    for line in tree.splitlines():
        match = WINDOW.match(line)
        if not match:
            continue
        indent = len(line) - len(line.lstrip())
        if depth is None:
            depth = indent
        if indent != depth:
            continue
        wid, name, width, height, _, _, x, y = match.groups()
        windows.append({"id": wid, "name": name or "", "width": int(width), "height": int(height),
                        "x": int(x), "y": int(y)})
    return windows
