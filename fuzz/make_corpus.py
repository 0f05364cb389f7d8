# Writes the seed corpus of the fuzz targets into fuzz/corpus/<target>/: tiny
# valid files of every format and version, and some truncated ones. The
# files are committed; run this again only to change them (python3 fuzz/make_corpus.py).
import struct, os
os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'corpus'))
os.makedirs('medit_mesh', exist_ok=True)
for d in ['medit_meshb','medit_sol','medit_solb','gmsh_ascii','gmsh_binary']: os.makedirs(d, exist_ok=True)
pts=[(0,0,0),(1,0,0),(0,1,0),(0,0,1)]
tets=[(1,2,3,4)]
tris=[(1,3,2),(1,2,4),(1,4,3),(2,3,4)]
def ascii_mesh(extra=''):
    s='MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n4\n'
    s+=''.join('%g %g %g 0\n'%p for p in pts)
    s+='\nTriangles\n4\n'+''.join('%d %d %d %d\n'%(t+(i+1,)) for i,t in enumerate(tris))
    s+='\nTetrahedra\n1\n1 2 3 4 1\n'+extra+'\nEnd\n'
    return s
full=ascii_mesh()
open('medit_mesh/tet.mesh','w').write(full)
open('medit_mesh/tet-features.mesh','w').write(ascii_mesh('\nEdges\n2\n1 2 1\n2 3 1\n\nCorners\n2\n1\n2\n\nRidges\n1\n1\n\nRequiredVertices\n1\n3\n\nRequiredEdges\n1\n2\n\nRequiredTriangles\n1\n4\n\nNormals\n1\n0 0 1\n# a comment\n'))
open('medit_mesh/tet-truncated.mesh','w').write(full[:len(full)*2//3])
open('medit_mesh/tet-late-vertices.mesh','w').write('MeshVersionFormatted 1\nDimension 3\nTetrahedra\n1\n1 2 3 4 0\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n')

def meshb(version, features=False):
    ib = 8 if version==4 else 4; rb = 4 if version==1 else 8; pb = 8 if version>=3 else 4
    I = 'q' if ib==8 else 'i'; R = 'f' if rb==4 else 'd'; P = 'q' if pb==8 else 'i'
    out=bytearray(struct.pack('<ii',1,version))
    def record(code, content):
        nonlocal out
        nxt=len(out)+4+pb+len(content)
        out+=struct.pack('<i',code)+struct.pack('<'+P,nxt)+content
    record(3, struct.pack('<i',3))
    c=struct.pack('<'+I,4)+b''.join(struct.pack('<'+R*3+I,*p,0) for p in pts); record(4,c)
    c=struct.pack('<'+I,4)+b''.join(struct.pack('<'+I*4,*t,i+1) for i,t in enumerate(tris)); record(6,c)
    c=struct.pack('<'+I,1)+struct.pack('<'+I*5,1,2,3,4,1); record(8,c)
    if features:
        record(5, struct.pack('<'+I,1)+struct.pack('<'+I*3,1,2,1))
        record(13, struct.pack('<'+I,2)+struct.pack('<'+I*2,1,2))
        record(14, struct.pack('<'+I,1)+struct.pack('<'+I,1))
        record(60, struct.pack('<'+I,0))  # a keyword the reader skips
    out+=struct.pack('<i',54)+struct.pack('<'+P,0)
    return bytes(out)
for v in (1,2,3,4): open('medit_meshb/tet-v%d.meshb'%v,'wb').write(meshb(v))
b=meshb(2,True); open('medit_meshb/tet-features-v2.meshb','wb').write(b)
open('medit_meshb/tet-truncated.meshb','wb').write(b[:len(b)//2])
be=bytearray(meshb(2)); # other byte order: swap every 4-byte word (all fields are 4 or 8 bytes; v2 ints are 4, reals 8)
open('medit_sol/sizes.sol','w').write('MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n4\n1 1\n0.5\n0.5\n0.25\n1\n\nEnd\n')
open('medit_sol/tensors.sol','w').write('MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n3 1 2 3\n1 2 3 4 0 0 0 1 0 0 0 1\n5 6 7 8 0 0 0 1 0 0 0 1\nEnd\n')
s='MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 3\n1 1 0 1 0 0 1\n2 4 0 4 0 0 4\n3 9 0 9 0 0 9\nEnd\n'
open('medit_sol/truncated.sol','w').write(s[:len(s)-20])
def solb(version, kinds, n):
    ib = 8 if version==4 else 4; rb = 4 if version==1 else 8; pb = 8 if version>=3 else 4
    I = 'q' if ib==8 else 'i'; R = 'f' if rb==4 else 'd'; P = 'q' if pb==8 else 'i'
    size={1:1,2:3,3:6}
    out=bytearray(struct.pack('<ii',1,version))
    def record(code, content):
        nonlocal out
        nxt=len(out)+4+pb+len(content)
        out+=struct.pack('<i',code)+struct.pack('<'+P,nxt)+content
    record(3, struct.pack('<i',3))
    c=struct.pack('<'+I,n)+struct.pack('<i',len(kinds))+b''.join(struct.pack('<i',k) for k in kinds)
    vals=sum(size[k] for k in kinds)
    for v in range(n): c+=b''.join(struct.pack('<'+R,1.0+0.5*j+v) for j in range(vals))
    record(62,c)
    out+=struct.pack('<i',54)+struct.pack('<'+P,0)
    return bytes(out)
for v in (1,2,3,4): open('medit_solb/sizes-v%d.solb'%v,'wb').write(solb(v,[1],4))
b=solb(2,[3,1,2],2); open('medit_solb/fields-v2.solb','wb').write(b)
open('medit_solb/truncated.solb','wb').write(b[:len(b)-13])
# gmsh
def gmsh_ascii():
    s='$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 "volume"\n$EndPhysicalNames\n'
    s+='$Entities\n0 0 1 1\n1 0 0 0 1 1 1 1 2 0\n1 0 0 0 1 1 1 1 1 1 1\n$EndEntities\n'
    s+='$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n'
    s+='$Elements\n2 5 1 5\n2 1 2 4\n1 1 3 2\n2 1 2 4\n3 1 4 3\n4 2 3 4\n3 1 4 1\n5 1 2 3 4\n$EndElements\n$Comments\nskipped\n$EndComments\n'
    return s
g=gmsh_ascii()
open('gmsh_ascii/tet.msh','w').write(g)
open('gmsh_ascii/tet-truncated.msh','w').write(g[:len(g)*2//3])
open('gmsh_ascii/tet-sparse-tags.msh','w').write('$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n2 4 10 1000\n3 1 0 2\n1000\n10\n0 0 0\n1 0 0\n3 1 1 2\n20\n30\n0 1 0 0.5 0.5 0.5\n0 0 1 0.1 0.2 0.3\n$EndNodes\n$Elements\n1 1 7 7\n3 1 4 1\n7 1000 10 20 30\n$EndElements\n')
def gmsh_binary():
    out=bytearray(b'$MeshFormat\n4.1 1 8\n'+struct.pack('<i',1)+b'\n$EndMeshFormat\n')
    out+=b'$Entities\n'+struct.pack('<QQQQ',0,0,0,1)+struct.pack('<i',1)+struct.pack('<dddddd',0,0,0,1,1,1)+struct.pack('<Q',1)+struct.pack('<i',7)+struct.pack('<Q',0)+b'\n$EndEntities\n'
    out+=b'$Nodes\n'+struct.pack('<QQQQ',1,4,1,4)+struct.pack('<iii',3,1,0)+struct.pack('<Q',4)+struct.pack('<QQQQ',1,2,3,4)
    for p in pts: out+=struct.pack('<ddd',*p)
    out+=b'\n$EndNodes\n'
    out+=b'$Elements\n'+struct.pack('<QQQQ',1,1,1,1)+struct.pack('<iii',3,1,4)+struct.pack('<Q',1)+struct.pack('<QQQQQ',1,1,2,3,4)+b'\n$EndElements\n'
    return bytes(out)
g=gmsh_binary()
open('gmsh_binary/tet.msh','wb').write(g)
open('gmsh_binary/tet-truncated.msh','wb').write(g[:len(g)-30])
# headerless body (the target adds the binary header in front)
body=g[g.index(b'$EndMeshFormat\n')+len(b'$EndMeshFormat\n'):]
open('gmsh_binary/body-only','wb').write(body)
# ugrid, mapbc, su2, vtu (issue 22)
for d in ['ugrid_ascii','ugrid_binary','mapbc','su2','vtu']: os.makedirs(d, exist_ok=True)
def ugrid_ascii():
    s='4 4 0 1 0 0 0\n'+''.join('%g %g %g\n'%p for p in pts)
    s+=''.join('%d %d %d\n'%t for t in tris)+'1\n1\n2\n3\n1 2 3 4\n'
    return s
u=ugrid_ascii()
open('ugrid_ascii/tet.ugrid','w').write(u)
open('ugrid_ascii/tet-truncated.ugrid','w').write(u[:len(u)*2//3])
def ugrid_binary(e, counts=(4,4,0,1,0,0,0)):
    out=bytearray(struct.pack(e+'7i',*counts))
    for p in pts: out+=struct.pack(e+'ddd',*p)
    for t in tris: out+=struct.pack(e+'3i',*t)
    out+=struct.pack(e+'4i',1,1,2,3)+struct.pack(e+'4i',1,2,3,4)
    return bytes(out)
b=ugrid_binary('<')
open('ugrid_binary/tet.lb8.ugrid','wb').write(b)
open('ugrid_binary/tet-big-endian','wb').write(ugrid_binary('>'))
open('ugrid_binary/tet-truncated.lb8.ugrid','wb').write(b[:len(b)-10])
open('mapbc/case.mapbc','w').write('3\n1 4000 wall\n2 5000 farfield\n3 3000 # no name\n')
open('mapbc/bad.mapbc','w').write('2\n1 4000 wall\n1\n')
su2='''% tet
NDIME= 3
NELEM= 1
10 0 1 2 3 0
NPOIN= 4 4
0 0 0 0
1 0 0 1
0 1 0 2
0 0 1 3
NMARK= 2
MARKER_TAG= wall
MARKER_ELEMS= 1
5 0 2 1
MARKER_TAG=7
MARKER_ELEMS= 3
5 0 1 3
5 0 3 2
5 1 2 3
FFD_NBOX= 0
'''
open('su2/tet.su2','w').write(su2)
open('su2/tet-truncated.su2','w').write(su2[:len(su2)//2])
open('su2/late-points.su2','w').write('NDIME=3\nNMARK=1\nMARKER_TAG= w\nMARKER_ELEMS= 1\n5 0 1 2\nNELEM=1\n10 0 1 2 3\nNPOIN=4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n')
import base64, zlib
def zlib_blocks(data, block=32):
    # VTK's compressed layout: [blocks, block size, last block's size, compressed sizes] then the streams
    parts=[zlib.compress(data[i:i+block]) for i in range(0,len(data),block)]
    return struct.pack('<%dI'%(3+len(parts)),len(parts),block,len(data)%block,*map(len,parts)), b''.join(parts)
def vtu(encoding, compressed=False):
    arrays=[('CellData','Int32','ref',1,'i',[1,5]),('PointData','Int32','ref',1,'i',[0,0,0,0]),
            ('Points','Float64','Points',3,'d',[c for p in pts for c in p]),
            ('Cells','Int64','connectivity',1,'q',[0,1,2,3,0,2,1]),('Cells','Int64','offsets',1,'q',[4,7]),
            ('Cells','UInt8','types',1,'B',[10,5])]
    sections={}
    appended=b''
    for sec,t,name,nc,f,v in arrays:
        data=struct.pack('<%d%s'%(len(v),f),*v); head=struct.pack('<I',len(data))
        if compressed: head,data=zlib_blocks(data)
        if encoding=='ascii': x='<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="ascii">%s</DataArray>\n'%(t,name,nc,' '.join(map(str,v)))
        elif encoding=='binary': x='<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="binary">%s%s</DataArray>\n'%(t,name,nc,base64.b64encode(head).decode(),base64.b64encode(data).decode())
        else:
            x='<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="appended" offset="%d"/>\n'%(t,name,nc,len(appended)); appended+=head+data
        sections.setdefault(sec,'')
        sections[sec]+=x
    s='<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt32"%s>\n<UnstructuredGrid>\n<Piece NumberOfPoints="4" NumberOfCells="2">\n'%(' compressor="vtkZLibDataCompressor"' if compressed else '')
    for sec in ['PointData','CellData','Points','Cells']: s+='<%s>\n%s</%s>\n'%(sec,sections[sec],sec)
    s+='</Piece>\n</UnstructuredGrid>\n'
    out=s.encode()
    if appended: out+=b'<AppendedData encoding="raw">\n_'+appended+b'\n</AppendedData>\n'
    return out+b'</VTKFile>\n'
for e in ['ascii','binary','appended']: open('vtu/tet-%s.vtu'%e,'wb').write(vtu(e))
v=vtu('appended'); open('vtu/tet-truncated.vtu','wb').write(v[:len(v)-40])
for e in ['binary','appended']: open('vtu/tet-zlib-%s.vtu'%e,'wb').write(vtu(e, compressed=True))
# local parameter files (issue 22: ar3 adapt --local-parameters)
os.makedirs('local_parameters', exist_ok=True)
open('local_parameters/case.par','w').write('# fine on the body, coarse on the farfield\npatch wall hmax=0.02 hausd=0.001\n'
    'patch "far field" hmin=0.5 hausd=0.1\npatch 5 hmin=1e-3 hmax=2\nsubdomain fluid hmax=0.25\nsubdomain 2 hmin=0.125\n')
open('local_parameters/bad.par','w').write('patch wall hmax=1\npatch 1 hmin=0.1\nsubdomain 1 hausd=0.1\n')
