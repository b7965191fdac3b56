#!/usr/bin/env python3
"""The communication model of distributed runs (docs/distributed.md, "A model"): the paper's
section 4 box scaled to 1e9 nodes (880 x 880 x 1320, periodic in x and y) with 1e9 solute
particles, blocks as solver/common/block_decomposition.cpp chooses them, and the stated
assumptions: 17 ns per node-update and 25 ns per particle per lattice step on one core (this
machine's one-thread figures), latency 2 us, 1 GB/s per rank. Prints CSV."""
import math
cells=(880,880,1320); periodic=(True,True,False)
tf=17e-9; ts=25e-9; alpha=2e-6; beta=1e9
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
print("P,blocks,block,nodes_per_rank,comp_ms,halo_MB_per_exchange,msgs_per_step,comm_ms,E_no_overlap,E_overlap,halo_over_compute_bytes")
for P in (64,1024,16384):
    p=choose(P); L=[cells[a]/p[a] for a in range(3)]
    n=N/P; m=M/P
    ext=[L[a]+(4 if p[a]>1 else 0) for a in range(3)]
    byt=0; msgs=0
    for a in range(3):
        if p[a]==1: continue
        area=ext[(a+1)%3]*ext[(a+2)%3]
        byt+=2*2*19*4*area; msgs+=2
    comp=n*tf+m*ts
    comm=0.5*(msgs*alpha+byt/beta)+0.5*(12*alpha+math.log2(P)*alpha)
    print(f"{P},{p[0]}x{p[1]}x{p[2]},{L[0]:.0f}x{L[1]:.0f}x{L[2]:.0f},{n:.3g},{comp*1e3:.3g},{byt/1e6:.3g},{msgs/2+6+math.log2(P)/2:.1f},{comm*1e3:.3g},{comp/(comp+comm):.2f},{min(1,comp/comm) if comm>0 else 1:.2f},{byt/2/(n*152):.3f}")
