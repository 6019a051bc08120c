"""What the Python tests under tests/io share: running roughvib, failing with a message, and the
independent numpy/scipy reading of a record's largest lines and shaft orders."""
import subprocess
import sys

import numpy as np
import scipy.optimize
import scipy.signal


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def need(cond, msg):
    if not cond:
        fail(msg)
    print("ok", msg)


def run(roughvib, args, code=0):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=300)
    if p.returncode != code:
        fail(f"{args}: exit {p.returncode}, expected {code}\nstdout: {p.stdout}\nstderr: {p.stderr}")
    return p


def lines(x, fs, band_Hz):
    """The three largest spectral lines in band_Hz, computed independently of roughvib: the
    amplitude spectrum of the mean-free signal under a periodic Hann window over the whole record;
    its local maxima (find_peaks); the eight highest bins each refined to the frequency where the
    windowed DTFT |sum_k w_k x_k exp(-2 pi i f k / fs)| peaks within +-1 bin (the maximum-
    likelihood frequency of one tone in white noise), ranked by that peak magnitude, lines within
    two bins of a larger one dropped."""
    x = np.asarray(x, float) - np.mean(x)
    n = len(x)
    xw = x * scipy.signal.get_window("hann", n, fftbins=True)
    a = np.abs(np.fft.rfft(xw))
    df = fs / n
    lo, hi = int(np.ceil(band_Hz[0] / df)), int(np.floor(band_Hz[1] / df))
    idx, _ = scipy.signal.find_peaks(a[lo:hi + 1])
    idx = idx + lo
    k = np.arange(n)
    refined = []
    for b in idx[np.argsort(a[idx])[::-1][:8]]:
        def neg(f):
            return -abs(np.dot(xw, np.exp(-2j * np.pi * f / fs * k)))
        r = scipy.optimize.minimize_scalar(neg, bounds=((b - 1) * df, (b + 1) * df), method="bounded",
                                           options={"xatol": 1e-5})
        refined.append((-r.fun, r.x))
    # Lines closer than the Hann main lobe's half-width (2 bins) to a larger one are not resolved
    # from it (a decaying mode's skirt, a sidelobe): keep the larger.
    kept = []
    for mag, f in sorted(refined, reverse=True):
        if all(abs(f - g) > 2 * df for _, g in kept):
            kept.append((mag, f))
    return [f for _, f in kept[:3]]


def order_line(x, fs, f_Hz, tol_Hz):
    """The largest line within f_Hz +- tol_Hz (e.g. a shaft order), independently of roughvib:
    frequency where the Hann-windowed DTFT peaks (as in lines()) and how far it stands above the
    local floor [dB]: the peak bin's power over the median bin power within +-64 bins, the line's
    own +-8 bins excluded, over ln 2 (the median of an exponential variable is ln 2 times its
    mean). Returns (frequency_Hz, floor_dB)."""
    x = np.asarray(x, float) - np.mean(x)
    n = len(x)
    xw = x * scipy.signal.get_window("hann", n, fftbins=True)
    p = np.abs(np.fft.rfft(xw)) ** 2
    df = fs / n
    lo, hi = int(np.ceil((f_Hz - tol_Hz) / df)), int(np.floor((f_Hz + tol_Hz) / df))
    b = lo + int(np.argmax(p[lo:hi + 1]))
    k = np.arange(n)
    r = scipy.optimize.minimize_scalar(lambda f: -abs(np.dot(xw, np.exp(-2j * np.pi * f / fs * k))),
                                       bounds=((b - 1) * df, (b + 1) * df), method="bounded",
                                       options={"xatol": 1e-5})
    near = np.r_[p[max(1, b - 64):b - 8], p[b + 9:b + 65]]
    return r.x, 10 * np.log10(p[b] / (np.median(near) / np.log(2)))
