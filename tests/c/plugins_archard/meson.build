# Tests of the archard plugin through the public scene API (suite 'plugins'): the DEM's
# per-triangle contact fields are prescribed, not computed.  Deterministic, each case < 1 s.
test_archard = executable('test_archard', 'test_archard.c', dependencies: [wear_dep, m_dep])
foreach what : ['block', 'volume', 'band', 'through', 'hardness', 'steps', 'choteborsky',
                'rigid', 'checkpoint']
  test('archard_' + what, test_archard, args: [what], env: test_env, suite: 'plugins',
    timeout: 60, depends: [wear_plugin_archard, wear_plugin_decay])
endforeach
