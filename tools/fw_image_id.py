#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Write (or check) the image id of a firmware image in two flash regions.

The STM32F4 image has code in sectors 0-1 and in sector 4 (stm32f446re.ld),
programmed as two pieces. Its boot (hal_stm32f4.c cm_early_init) runs only
if two words agree: f4_image_id_hot (sectors 0-1) and f4_image_id_cold
(sector 4). This tool, run after the link, sets both to the image's id:
the CRC-32 (zlib's) of every loadable byte of the ELF, in address order,
with the two words taken as zero; never 0 (what the compiler leaves, so an
unpatched image halts) nor 0xFFFFFFFF (erased flash).

  fw_image_id.py ELF            write the id into ELF (in place)
  fw_image_id.py --check ELF    exit 1 unless both words hold the id
"""
import argparse
import struct
import sys
import zlib

SYMS = ("f4_image_id_hot", "f4_image_id_cold")


class Elf32:
    def __init__(self, data):
        if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
            raise ValueError("not a little-endian ELF32 file")
        self.data = data
        (self.phoff, self.shoff, _, _, self.phentsize, self.phnum, self.shentsize,
         self.shnum, _) = struct.unpack_from("<IIIHHHHHH", data, 28)
        self.sections = [struct.unpack_from("<IIIIIIIIII", data, self.shoff + i * self.shentsize)
                         for i in range(self.shnum)]

    def segments(self):
        """(vaddr, file offset, size in file) of each PT_LOAD with file bytes."""
        out = []
        for i in range(self.phnum):
            (p_type, off, vaddr, paddr, filesz, _, _, _) = struct.unpack_from(
                "<IIIIIIII", self.data, self.phoff + i * self.phentsize)
            if p_type == 1 and filesz:
                out.append((paddr, off, filesz))
        return sorted(out)

    def symbol(self, name):
        """File offset of a data symbol's bytes."""
        for sh in self.sections:
            if sh[1] != 2:  # SHT_SYMTAB
                continue
            strtab = self.sections[sh[6]]
            for k in range(sh[5] // sh[9]):
                st_name, st_value, st_size, _, _, st_shndx = struct.unpack_from(
                    "<IIIBBH", self.data, sh[4] + k * sh[9])
                end = self.data.index(b"\0", strtab[4] + st_name)
                sym = self.data[strtab[4] + st_name:end].decode()
                # a block-scope static is NAME.N (gcc's local label)
                if sym == name or (sym.startswith(name + ".") and sym[len(name) + 1:].isdigit()):
                    if st_size != 4 or not 0 < st_shndx < len(self.sections):
                        raise ValueError("%s is not a 4-byte object" % name)
                    sec = self.sections[st_shndx]
                    if sec[1] == 8:  # SHT_NOBITS
                        raise ValueError("%s has no bytes in the file" % name)
                    return sec[4] + st_value - sec[3]
        raise ValueError("no symbol %s" % name)


def image_id(elf, offsets):
    data = bytearray(elf.data)
    for o in offsets:
        data[o:o + 4] = b"\0\0\0\0"
    crc = 0
    for _, off, size in elf.segments():
        crc = zlib.crc32(data[off:off + size], crc)
    return 1 if crc in (0, 0xFFFFFFFF) else crc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("elf")
    ap.add_argument("--check", action="store_true", help="verify instead of write")
    a = ap.parse_args(argv)
    try:
        with open(a.elf, "rb") as f:
            elf = Elf32(f.read())
        offs = [elf.symbol(s) for s in SYMS]
    except (OSError, ValueError) as e:
        print("fw_image_id: %s: %s" % (a.elf, e), file=sys.stderr)
        return 2
    want = image_id(elf, offs)
    have = [struct.unpack_from("<I", elf.data, o)[0] for o in offs]
    if a.check:
        if have != [want, want]:
            print("fw_image_id: %s: image id words %s, expected 0x%08x in both" % (
                a.elf, " ".join("0x%08x" % h for h in have), want), file=sys.stderr)
            return 1
        print("fw_image_id: %s: image id 0x%08x in both regions" % (a.elf, want))
        return 0
    data = bytearray(elf.data)
    for o in offs:
        struct.pack_into("<I", data, o, want)
    with open(a.elf, "r+b") as f:
        f.write(data)
    print("fw_image_id: %s: image id 0x%08x" % (a.elf, want))
    return 0


if __name__ == "__main__":
    sys.exit(main())
