import struct, zlib, sys
def chunk(t, d, ln=None):
    if ln is None: ln=len(d)
    return struct.pack('>I', ln)+t+d+struct.pack('>I', zlib.crc32(t+d)&0xffffffff)
def png(w,h,ctype,depth,rows,extra=b'',plte=None):
    ihdr=struct.pack('>IIBBBBB',w,h,depth,ctype,0,0,0)
    raw=b''.join(b'\0'+r for r in rows)
    out=b'\x89PNG\r\n\x1a\n'+chunk(b'IHDR',ihdr)+extra
    if plte is not None: out+=chunk(b'PLTE',plte)
    return out+chunk(b'IDAT',zlib.compress(raw))+chunk(b'IEND',b'')
def tga_cmap(w,h,pal,idx,bits=16):
    hdr=struct.pack('<BBBHHBHHHHBB',0,1,1,0,len(pal)//3,24,0,0,w,h,bits,0)
    fmt={8:'B',16:'H'}[bits]
    return hdr+pal+struct.pack('<%d%s'%(len(idx),fmt),*idx)
def tiff(w,h,spp,data,compression=1,stripoff=None,bps=8,photometric=None,extras=None,stripbytes=None,sampleformat=None):
    # little-endian baseline TIFF, single strip
    if photometric is None: photometric = 1 if spp<3 else 2
    entries=[]
    hdr=b'II*\0'+struct.pack('<I',8)
    tags=[(256,4,1,w),(257,4,1,h)]
    nent_guess=0
    bpsval=bps
    tags.append((258,3,spp,bps))  # may need offset if spp>2
    tags.append((259,3,1,compression))
    tags.append((262,3,1,photometric))
    tags.append((273,4,1,None))  # strip offset
    tags.append((277,3,1,spp))
    tags.append((278,4,1,h))
    tags.append((279,4,1,len(data) if stripbytes is None else stripbytes))
    tags.append((284,3,1,1))
    nextra = spp - (1 if photometric in (0,1) else 3)
    if nextra>0: tags.append((338,3,nextra,0))
    if sampleformat: tags.append((339,3,spp,sampleformat))
    tags.sort()
    ifd_size=2+12*len(tags)+4
    extra_area=b''
    base=8+ifd_size
    ent=b''
    vals={}
    # compute extra arrays
    for (tag,typ,cnt,val) in tags:
        pass
    out=b''
    area=b''
    def place(b):
        nonlocal area
        off=base+len(area); area+=b
        if len(area)%2: area+=b'\0'
        return off
    recs=[]
    for (tag,typ,cnt,val) in tags:
        if tag==273: recs.append([tag,typ,cnt,None]); continue
        if typ==3 and cnt>2:
            off=place(struct.pack('<%dH'%cnt,*([val]*cnt)))
            recs.append([tag,typ,cnt,('off',off)])
        else:
            recs.append([tag,typ,cnt,val])
    dataoff=base+len(area)
    if stripoff is None: stripoff=dataoff
    ifd=struct.pack('<H',len(recs))
    for tag,typ,cnt,val in recs:
        if tag==273: val=stripoff
        if isinstance(val,tuple):
            ifd+=struct.pack('<HHII',tag,typ,cnt,val[1])
        elif typ==3:
            if cnt==1: ifd+=struct.pack('<HHIHH',tag,typ,cnt,val,0)
            else: ifd+=struct.pack('<HHIHH',tag,typ,cnt,val,val)
        else:
            ifd+=struct.pack('<HHII',tag,typ,cnt,val)
    ifd+=struct.pack('<I',0)
    return hdr+ifd+area+data
def exr_attr(name,typ,val):
    return name+b'\0'+typ+b'\0'+struct.pack('<i',len(val))+val
def exr(w,h,chans,blocks=None,ptype=2,compression=0):
    # chans: list of names; blocks: list of (y, bytes) ; default full zero data
    cl=b''.join(c+b'\0'+struct.pack('<iB3xii',ptype,0,1,1) for c in sorted(chans))+b'\0'
    box=struct.pack('<iiii',0,0,w-1,h-1)
    hdr=(b'\x76\x2f\x31\x01'+struct.pack('<I',2)+exr_attr(b'channels',b'chlist',cl)
      +exr_attr(b'compression',b'compression',bytes([compression]))
      +exr_attr(b'dataWindow',b'box2i',box)+exr_attr(b'displayWindow',b'box2i',box)
      +exr_attr(b'lineOrder',b'lineOrder',b'\0')+exr_attr(b'pixelAspectRatio',b'float',struct.pack('<f',1))
      +exr_attr(b'screenWindowCenter',b'v2f',struct.pack('<ff',0,0))+exr_attr(b'screenWindowWidth',b'float',struct.pack('<f',1))+b'\0')
    bs={0:4,2:4,1:2}[ptype]
    if blocks is None:
        blocks=[(y,b'\0'*(w*bs*len(chans))) for y in range(h)]
    off=len(hdr)+8*len(blocks)
    table=b''; body=b''
    for y,d in blocks:
        table+=struct.pack('<Q',off+len(body))
        body+=struct.pack('<ii',y,len(d))+d
    return hdr+table+body
def exr_box(w_box,chans=[b'Y'],ptype=2,blocks=[]):
    cl=b''.join(c+b'\0'+struct.pack('<iB3xii',ptype,0,1,1) for c in sorted(chans))+b'\0'
    box=struct.pack('<iiii',*w_box)
    hdr=(b'\x76\x2f\x31\x01'+struct.pack('<I',2)+exr_attr(b'channels',b'chlist',cl)
      +exr_attr(b'compression',b'compression',b'\0')
      +exr_attr(b'dataWindow',b'box2i',box)+exr_attr(b'displayWindow',b'box2i',box)
      +exr_attr(b'lineOrder',b'lineOrder',b'\0')+exr_attr(b'pixelAspectRatio',b'float',struct.pack('<f',1))
      +exr_attr(b'screenWindowCenter',b'v2f',struct.pack('<ff',0,0))+exr_attr(b'screenWindowWidth',b'float',struct.pack('<f',1))+b'\0')
    return hdr+b''.join(blocks)
