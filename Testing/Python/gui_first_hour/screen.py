"""Screenshots of the whole X screen, with the standard library only: reads what
`xwd -root` writes (a TrueColor ZPixmap of 24 or 32 bits a pixel) into an infofusion_gui
Image (which crops; infofusion_gui.read_png reads PNGs back), writes 8-bit RGB PNGs, and
parses `xwininfo -root -tree` into the top-level windows. Its users have Testing/Python
on sys.path (run_first_hour_test.py, and its PYTHONPATH for paraview)."""
import re
import struct
import zlib

from infofusion_gui import Image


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
