# Writes the damaged OpenEXR, TIFF and Targa files of this folder (python3 make.py); the JPEG and
# DPX files were cut from files kaiten wrote (see README.md).
from mk import *
import struct
W=lambda n,b: open(n,'wb').write(b)
# references
W('black1.png',png(1,1,0,8,[b'\x00']))
W('black1x2.png',png(1,2,0,8,[b'\x00']*2))
W('black4.png',png(4,4,0,8,[b'\x00'*4]*4))
W('black1rgb.png',png(1,1,2,8,[b'\0\0\0']))
W('rgb_a.png',png(2,2,2,8,[b'\x80\x40\x20'*2]*2))
W('rgb_0.png',png(2,2,2,8,[b'\x00'*6]*2))
rows=[b''.join(bytes([x*16,y*16,128]) for x in range(16)) for y in range(16)]
W('grad16.png',png(16,16,2,8,rows)); W('black16.png',png(16,16,2,8,[b'\0'*48]*16))
# 1
W('t1_cmap.tga',tga_cmap(4,4,b'\x10\x20\x30'*4,[0xffff]*16))
W('t1_ok.tga',tga_cmap(4,4,b'\x10\x20\x30'*4,[0]*16))
W('t1_pal1.tga',tga_cmap(1,1,b'\x10\x20\x30',[0xffff]))
# 2
W('ga.png',png(1,1,4,8,[b'\x80\xff']))
W('t5ch.tif',tiff(1,1,5,bytes([10,20,30,40,50])))
# 3
W('e3_short.exr',exr(8,1,[b'Y'],blocks=[(0,struct.pack('<f',0.5))]))
W('e3_ok.exr',exr(8,1,[b'Y']))
W('x_half.exr',exr(8,1,[b'Y'],blocks=[(0,b'\0\x38')],ptype=1))
W('x_half_ok.exr',exr(8,1,[b'Y'],ptype=1))
W('x_uint.exr',exr(8,1,[b'Y'],blocks=[(0,b'\x01\0\0\0')],ptype=0))
# 4
base=png(1,1,0,8,[b'\x80']); W('g1.png',base)
for t in (b'tEXt',b'zTXt',b'iTXt'):
    W('p4_%s.png'%t.decode(), base[:33]+struct.pack('>I',0x7ffffff0)+t+b'k\0abc'+b'\0'*4+base[33:])
# 5
W('t5_badcomp.tif',tiff(1,1,1,b'\xff',compression=12345))
W('t5_badcomp12.tif',tiff(1,2,1,b'\xff'*2,compression=12345))
W('t5_offpast.tif',tiff(1,1,1,b'\xff',stripoff=100000))
W('t5_offpast12.tif',tiff(1,2,1,b'\xff'*2,stripoff=100000))
W('t5_lzw.tif',tiff(1,1,1,b'\xff\xff\xff\xff',compression=5))
W('t5_lzw_eoi12.tif',tiff(1,2,1,b'\x80\x40\x40',compression=5))
W('t5_lzw_eoi4.tif',tiff(4,4,1,b'\x80\x40\x40',compression=5))
W('t5_zip_junk.tif',tiff(4,4,1,b'\x78\x9c\x03\x00\x00\x00\x00\x01',compression=8))
W('t5_trunc0.tif',tiff(4,4,1,b'\x00', stripbytes=16))
W('t5_trunc.tif',tiff(4,4,1,b'\xff'*5, stripbytes=16))
W('p5_max0.pgm',b'P5 1 1 0\n\x00')
# 7
W('p_ok.pgm',b'P5 2 2 255\n\x00\x00\x00\x00')
W('p_trunc.pgm',b'P5 2 2 255\n\x00')
W('p_trunc.ppm',b'P6 2 2 255\n\x00')
W('f_trunc.pfm',b'Pf\n2 2\n-1.0\n'+struct.pack('<f',0))
W('f_ok.pfm',b'Pf\n2 2\n-1.0\n'+struct.pack('<4f',0,0,0,0))
W('m_p1.pbm',b'P1 2 2\n1\n')
W('e7_magic.exr',open('e3_ok.exr','rb').read()[:4])
W('e7_halfblk.exr',open('e3_ok.exr','rb').read()[:-10])
W('e7_1byte.exr',b'\x76')
W('q_bps3.tif',tiff(2,2,1,b'\xff\xff',bps=3))
W('q_spp0.tif',tiff(1,1,0,b'\xff',photometric=1))
# 9
W('p9_pal.png',png(1,1,3,8,[b'\x05'],plte=b'\xff\xff\xff'))
# new
hdr=lambda *a: struct.pack('<BBBHHBHHHHBB',*a)
W('g_cmapfirst.tga',hdr(0,1,1,60000,1,24,0,0,1,1,8,0)+b'\xff\xff\xff'+b'\x00')
W('g_cmapfirst0.tga',hdr(0,1,1,1,1,24,0,0,1,1,8,0)+b'\xff\xff\xff'+b'\x00')
W('g_rlecmap.tga',hdr(0,1,9,0,1,24,0,0,2,2,16,0)+b'\xff\xff\xff'+b'\x83\xff\xff')
W('g_cmap15.tga',hdr(0,1,1,0,1,15,0,0,1,1,16,0)+b'\xff\x7f'+b'\xff\xff')
W('g_cmap8.tga',tga_cmap(1,1,b'\xff\xff\xff',[200],bits=8))
W('f_s0.pfm',b'Pf\n1 1\n0\n'+struct.pack('<f',0.5))
W('f_half.pfm',b'Pf\n1 1\n-1.0\n'+struct.pack('<f',0.5))
W('n_huge.tif',tiff(100000,100000,1,b'\0'))
W('n_huge_just.tif',tiff(8192,8192,1,b'\0'))
W('x_minmax.exr',exr_box((-2**31+1,-2**31+1,2**31-2,2**31-2)))
W('m_max70k.pgm',b'P5 1 1 70000\n\x00\x01\x00')
W('m_ascii_over.pgm',b'P2 1 1 10\n999\n')
W('q_photo99.tif',tiff(1,2,1,b'\xff\xff',photometric=99))
