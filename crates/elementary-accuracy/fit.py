import mpmath as mp, struct
mp.mp.dps = 50
zmax = (mp.mpf(7)/16)**2
def f(z):
    if z == 0: return mp.mpf(-1)/3
    s = mp.sqrt(z)
    return (mp.atan(s) - s)/(s*z)
def f32(v): return struct.unpack('f', struct.pack('f', float(v)))[0]
for N, name, conv in [(11, "P64", float), (5, "P32", f32)]:
    c, err = mp.chebyfit(f, [0, zmax], N, error=True)
    c = list(reversed(c))  # lowest degree first
    print(name, "err", mp.nstr(err, 5))
    for x in c: print("   ", repr(conv(x)))
    # check error after rounding coefficients, as used: atan(u) ~ u + u*z*P(z)
    cr = [mp.mpf(conv(x)) for x in c]
    worst = 0
    for i in range(2001):
        u = mp.mpf(7)/16 * i/2000
        if u == 0: continue
        z = u*u
        p = sum(cr[k]*z**k for k in range(N))
        approx = u + u*z*p
        e = abs(approx/mp.atan(u) - 1)
        worst = max(worst, e)
    print("  rel err of u+u z P(z) vs atan(u), coefficients rounded:", mp.nstr(worst,5), mp.nstr(mp.log(worst,2),5))
def hilo(v, conv):
    hi = conv(v); lo = conv(v - mp.mpf(hi)); return hi, lo
for nm, v in [("atan(1/2)", mp.atan(0.5)), ("pi/4", mp.pi/4), ("pi/2", mp.pi/2), ("pi", mp.pi)]:
    print(nm, "f64", [repr(x) for x in hilo(v, float)], "f32", [repr(x) for x in hilo(v, f32)])
