"""Runs one example of examples/ with --quick into a fresh directory and checks the PNG it
writes: present, non-empty, a PNG signature and a whole IHDR chunk (ctest example_*)."""
import pathlib
import struct
import subprocess
import sys
import tempfile


def main():
    script, png_name = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="auvform-example-") as out:
        subprocess.run([sys.executable, script, out, "--quick"], check=True)
        png = pathlib.Path(out) / png_name
        data = png.read_bytes()
        assert len(data) > 1000, f"{png}: {len(data)} bytes"
        assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{png}: not a PNG signature"
        length, kind = struct.unpack(">I4s", data[8:16])
        width, height = struct.unpack(">II", data[16:24])
        assert kind == b"IHDR" and length == 13 and width > 100 and height > 100, f"{png}: bad IHDR"
        assert data[-8:-4] == b"IEND", f"{png}: truncated (no IEND chunk)"
        print(f"{png_name}: {width} x {height}, {len(data)} bytes")


if __name__ == "__main__":
    main()
