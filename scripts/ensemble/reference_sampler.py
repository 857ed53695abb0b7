"""An independent re-implementation of ensemble-grammar/1, written from docs/ensemble.md alone
(ChaCha8 and rand_core's seed expansion included; no code shared with src/primitives/grammar.rs).
A check of the pre-registered sampling steps, not part of the runner:

    python3 scripts/ensemble/reference_sampler.py K SEED

prints one line per vocabulary, `E0001 <motor strings in action order>`; tests/it/ensemble_sample.rs
compares it with `runner ensemble sample --count K --seed SEED`.
"""
import sys, itertools
from math import comb
from fractions import Fraction as F
M64 = (1 << 64) - 1
def rotl(x, n): return ((x << n) | (x >> (32 - n))) & 0xffffffff
def qr(s, a, b, c, d):
    s[a] = (s[a] + s[b]) & 0xffffffff; s[d] = rotl(s[d] ^ s[a], 16)
    s[c] = (s[c] + s[d]) & 0xffffffff; s[b] = rotl(s[b] ^ s[c], 12)
    s[a] = (s[a] + s[b]) & 0xffffffff; s[d] = rotl(s[d] ^ s[a], 8)
    s[c] = (s[c] + s[d]) & 0xffffffff; s[b] = rotl(s[b] ^ s[c], 7)
class ChaCha8:
    def __init__(self, seed, stream):
        st = seed; key = b''
        for _ in range(8):
            st = (st * 6364136223846793005 + 11634580027462260723) & M64
            xs = (((st >> 18) ^ st) >> 27) & 0xffffffff
            rot = st >> 59
            x = ((xs >> rot) | (xs << (32 - rot))) & 0xffffffff
            key += x.to_bytes(4, 'little')
        self.key = [int.from_bytes(key[4*i:4*i+4], 'little') for i in range(8)]
        self.stream = stream; self.ctr = 0; self.buf = []
    def block(self):
        init = [0x61707865, 0x3320646e, 0x79622d32, 0x6b206574] + self.key + [
            self.ctr & 0xffffffff, self.ctr >> 32, self.stream & 0xffffffff, self.stream >> 32]
        s = list(init)
        for _ in range(4):
            qr(s,0,4,8,12); qr(s,1,5,9,13); qr(s,2,6,10,14); qr(s,3,7,11,15)
            qr(s,0,5,10,15); qr(s,1,6,11,12); qr(s,2,7,8,13); qr(s,3,4,9,14)
        self.ctr += 1
        return [(a + b) & 0xffffffff for a, b in zip(s, init)]
    def next_u64(self):
        if len(self.buf) < 2: self.buf += self.block()
        lo, hi = self.buf[0], self.buf[1]; self.buf = self.buf[2:]
        return lo | (hi << 32)
def uniform(rng, m):
    limit = (M64 // m) * m
    while True:
        r = rng.next_u64()
        if r < limit: return r % m
L = '-0+x'
def mirror(p):
    return p[1] + p[0] + p[3] + p[2] + p[4] + {'+': '-', '-': '+'}.get(p[5], p[5])
def legs6(l):
    best = 0
    for pr in [[(0, 1), (2, 3)], [(0, 2), (1, 3)]]:
        pairs = [(l[a], l[b]) for a, b in pr]
        al = [a == b and a != 'x' for a, b in pairs]
        if al == [True, True]: s = 3 if pairs[0] == pairs[1] else 2
        elif al == [False, False]: continue
        else: s = 1
        best = max(best, 2 * s - 1 + any(al[i] and pairs[i][0] == '0' for i in range(2)))
    return best
def coord(p): return p[:4] == 'xxxx' or legs6(p[:4]) > 0
def home_steps(v):
    seen = {0}; frontier = [0]
    for steps in range(1, 7):
        nxt = []
        for done in frontier:
            for p in v:
                new = sum(1 << i for i in range(6) if p[i] != 'x' and not done >> i & 1)
                if new == 0 or any(new >> i & 1 and p[i] != '0' for i in range(6)): continue
                h = done | new
                if h == 63: return steps
                if h not in seen: seen.add(h); nxt.append(h)
        if not nxt: return None
        frontier = nxt
def valid(v):
    if len(v) not in (6, 7) or len(set(v)) != len(v): return False
    if any(p == 'xxxxxx' or not coord(p) or mirror(p) not in v for p in v): return False
    if not any(p[5] in '+-' for p in v): return False
    if not any(c in '+-' for p in v for c in p[:4]): return False
    h = home_steps(v)
    if h is None or h > 2: return False
    return F(sum(p.count('x') for p in v), 6 * len(v)) <= F(1, 2)
key = lambda p: [L.index(c) for c in p]
pool = [''.join(t) for t in itertools.product(L, repeat=6)]
pool = [p for p in pool if p != 'xxxxxx' and coord(p)]
classes = [[] for _ in range(12)]
for p in pool:
    m = mirror(p); k = p.count('x')
    if m == p: classes[k].append([p])
    elif key(p) < key(m): classes[6 + k].append([p, m])
def comps(n, T):
    out = []
    def rec(c, n, T, cur):
        if c == 12:
            if n == 0 and T == 0:
                w = 1
                for cl, cnt in zip(classes, cur): w *= comb(len(cl), cnt)
                if w: out.append((list(cur), w))
            return
        mem = 2 if c >= 6 else 1; x = mem * (c % 6); k = 0
        while k * mem <= n and k * x <= T and k <= len(classes[c]):
            rec(c + 1, n - k * mem, T - k * x, cur + [k]); k += 1
    rec(0, n, T, []); return out
def trange(s, n): return (0, 0) if s == 0 else (3 * n * (s - 1) // 4 + 1, 3 * n * s // 4)
PAPER = ["000000 +x+xx+ x+x+x- -x-xx+ x-x-x- +-+-x+ -+-+x-", "000000 --xx-x ++xx+x xx++xx --++x+ --++x-",
         "0000xx ++++xx ----xx --++xx xxxx00 0000x+ 0000x-", "000000 ++++-0 +-+-0+ -+-+0- --++-+ --++--",
         "000000 ++++-0 +-+-0+ -+-+0- --++x+ --++x-", "000000 ++++0x ----0x 0000-x 00000+ 00000- --++xx"]
def sample(K, seed):
    seen = {tuple(sorted(v.split(), key=key)) for v in PAPER}; out = []; cache = {}
    for i in range(K):
        rng = ChaCha8(seed, i); s, n = i % 5, 6 + (i // 5) % 2
        lo, hi = trange(s, n); T = lo + uniform(rng, hi - lo + 1)
        cs = cache.setdefault((n, T), comps(n, T)); total = sum(w for _, w in cs)
        while True:
            r = uniform(rng, total)
            for counts, w in cs:
                if r < w: break
                r -= w
            v = []
            for cl, cnt in zip(classes, counts):
                left = list(range(len(cl)))
                for _ in range(cnt): v += cl[left.pop(uniform(rng, len(left)))]
            v = sorted(v, key=key)
            if valid(v) and tuple(v) not in seen: break
        seen.add(tuple(v))
        for j in range(len(v) - 1, 0, -1):
            k = uniform(rng, j + 1); v[j], v[k] = v[k], v[j]
        out.append(v)
    return out
if __name__ == '__main__':
    K, seed = int(sys.argv[1]), int(sys.argv[2])
    for i, v in enumerate(sample(K, seed)): print(f"E{i+1:04}", ' '.join(v))
