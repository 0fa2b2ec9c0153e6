"""Part 8 of the report, beyond the paper: the broadband tuning beats the paper's and meets
the issue's targets, the roll tone is 20 dB below control off with the rejection, the
narrow coil is tuned (read from the session's `strip-analyze report` run)."""


def test_beyond_section(paper_report):
    out, results = paper_report
    text = (out / 'report.md').read_text()
    assert '## 8. Beyond the paper' in text and '](fig_beyond_broadband.png)' in text
    data = (out / 'fig_beyond_broadband.png').read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 10_000
    assert (out / 'beyond_broadband_spectra.csv').stat().st_size > 1000
    res = results['beyond']
    by_t = {r['tension_kgf']: r for r in res['tuning']}
    assert by_t[600.0]['broadband_db'] <= -6.5 and by_t[1300.0]['broadband_db'] <= -5.0
    for r in res['tuning']:
        assert r['broadband_db'] < r['paper_db'] - 1.0 and r['sampled_spectral_radius'] < 1
    for r in res['tone']:
        assert max(r['broadband_tone_db']) <= -20.0
        assert min(r['paper_db']) > -10.0  # the paper's PPF cuts the tone by a third only
    narrow = res['narrow']
    assert narrow['offsets_m'][-1] == 0.4
    assert all(r['sampled_spectral_radius'] < 1 for r in narrow['rows'])
