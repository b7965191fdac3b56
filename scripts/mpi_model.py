#!/usr/bin/env python3
"""The communication model of distributed runs (docs/distributed.md, "A model"): the paper's
section 4 box scaled to 1e9 nodes (880 x 880 x 1320, periodic in x and y) with 1e9 solute
particles, blocks as solver/common/block_decomposition.cpp chooses them, and the stated
assumptions: 17 ns per node-update and 25 ns per particle per lattice step on one core (this
machine's one-thread figures), latency 2 us, 1 GB/s per rank. Prints CSV.

A second table: the same case with metaball bodies, replicated on every rank (the DEM of every
body on every rank, scripts/mpi_bodies.sh measures its cost: DEM_BODY_S per body per lattice
step at the section 4 case's 100 DEM sub-steps), the coupled halo (3 layers every step) and the
force reduction (18 64-bit integers per body, one allreduce: log2 P latencies + bytes / beta).
The efficiency counts the DEM as work that one rank would do once: (P comp + t_dem) /
(P (comp + comm + t_dem + t_reduce)). bodies_break_even: the body count whose DEM takes as long
as a block's fluid and solute."""
import math
cells=(880,880,1320); periodic=(True,True,False)
tf=17e-9; ts=25e-9; alpha=2e-6; beta=1e9
DEM_BODY_S=50e-6  # per body per lattice step, 100 sub-steps (scripts/mpi_bodies.sh: 0.48-0.53 us per sub-step in two runs)
N=cells[0]*cells[1]*cells[2]; M=1e9
def surf(p):
    s=0
    for a in range(3):
        if p[a]==1: continue
        cuts=p[a] if periodic[a] else p[a]-1
        s+=2*cuts*cells[(a+1)%3]*cells[(a+2)%3]
    return s
def choose(P):
    best=None
    for pz in range(P,0,-1):
        if P%pz: continue
        for py in range(P//pz,0,-1):
            if (P//pz)%py: continue
            p=(P//pz//py,py,pz)
            if any(p[a]>1 and cells[a]//p[a]<4 for a in range(3)): continue
            s=surf(p)
            if best is None or s<best[0]: best=(s,p)
    return best[1]
def halo(p,L,layers):
    """Bytes and messages of one exchange of `layers` layers (19 float populations) for blocks
    p of L nodes: two slabs per split axis over the extended block's face."""
    ext=[L[a]+(2*layers if p[a]>1 else 0) for a in range(3)]
    byt=0; msgs=0
    for a in range(3):
        if p[a]==1: continue
        byt+=2*layers*19*4*ext[(a+1)%3]*ext[(a+2)%3]; msgs+=2
    return byt,msgs
print("P,blocks,block,nodes_per_rank,comp_ms,halo_MB_per_exchange,msgs_per_step,comm_ms,E_no_overlap,E_overlap,halo_over_compute_bytes")
for P in (64,1024,16384):
    p=choose(P); L=[cells[a]/p[a] for a in range(3)]
    n=N/P; m=M/P
    byt,msgs=halo(p,L,2)
    comp=n*tf+m*ts
    comm=0.5*(msgs*alpha+byt/beta)+0.5*(12*alpha+math.log2(P)*alpha)
    print(f"{P},{p[0]}x{p[1]}x{p[2]},{L[0]:.0f}x{L[1]:.0f}x{L[2]:.0f},{n:.3g},{comp*1e3:.3g},{byt/1e6:.3g},{msgs/2+6+math.log2(P)/2:.1f},{comm*1e3:.3g},{comp/(comp+comm):.2f},{min(1,comp/comm) if comm>0 else 1:.2f},{byt/2/(n*152):.3f}")

print()
print("P,bodies,comp_ms,coupled_comm_ms,dem_ms,reduce_ms,efficiency,bodies_break_even")
for P in (64,1024,16384):
    p=choose(P); L=[cells[a]/p[a] for a in range(3)]
    n=N/P; m=M/P
    comp=n*tf+m*ts
    byt,msgs=halo(p,L,3)
    comm=msgs*alpha+byt/beta+0.5*(12*alpha+math.log2(P)*alpha)
    for bodies in (1e3,1e4,1e5):
        dem=bodies*DEM_BODY_S
        red=math.log2(P)*alpha+18*8*bodies/beta
        eff=(P*comp+dem)/(P*(comp+comm+dem+red))
        print(f"{P},{bodies:.0e},{comp*1e3:.3g},{comm*1e3:.3g},{dem*1e3:.3g},{red*1e3:.3g},{eff:.2f},{comp/DEM_BODY_S:.0f}")
