summaries:
  liggghts:
    1:
      finest: finer/f0p025
      finest_fraction: 0.024988453849871733
      parting: 0.001
      horizon: 0.0005378400975648831
      orders:
        '0.001':
          box:
            p: 0.5739291500495376
            p_low: 0.3326171612588865
            p_high: 0.7928108088104159
            a: 1.9341572558870637e-07
            interval: +0.57, 95 % regression t-CI [+0.33, +0.79], n = 6
          energy:
            p: 0.5836251174370517
            p_low: 0.1786351187335367
            p_high: 0.9269910873259283
            a: 1.6458611843588034e-07
            interval: +0.58, 95 % regression t-CI [+0.18, +0.93], n = 6
        '0.01':
          box:
            p: 0.05000000095408032
            p_low: 0.05
            p_high: 0.5762862601381977
            a: 0.00018593668689591457
            interval: +0.05, 95 % regression t-CI [+0.05, +0.58], n = 6
          energy:
            p: 0.050000000928512596
            p_low: 0.05
            p_high: 1.0383679593065003
            a: 0.0013497776828281835
            interval: +0.05, 95 % regression t-CI [+0.05, +1.04], n = 6
        '0.1':
          box:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 1.0052921385088598
            a: 0.029566823666797998
            interval: +0.05, 95 % regression t-CI [+0.05, +1.01], n = 6
          energy:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 0.704983580751762
            a: 0.12072586822499198
            interval: +0.05, 95 % regression t-CI [+0.05, +0.70], n = 6
    2:
      finest: finer/f0p025
      finest_fraction: 0.024988453849871733
      parting: 0.001
      horizon: 0.01
      orders:
        '0.001':
          box:
            p: 0.9380536133577283
            p_low: 0.4192613679473703
            p_high: 1.3898128101263378
            a: 1.9290109209423623e-07
            interval: +0.94, 95 % regression t-CI [+0.42, +1.39], n = 6
          energy:
            p: 0.4373139460591137
            p_low: 0.05
            p_high: 0.9341448429790824
            a: 2.0033046242486149e-07
            interval: +0.44, 95 % regression t-CI [+0.05, +0.93], n = 6
        '0.01':
          box:
            p: 0.5117998274102131
            p_low: 0.07419805045857487
            p_high: 0.8768409682901258
            a: 2.3975745252133138e-05
            interval: +0.51, 95 % regression t-CI [+0.07, +0.88], n = 6
          energy:
            p: 0.050000001511803296
            p_low: 0.05
            p_high: 0.6459234489956017
            a: 0.0010881869410525925
            interval: +0.05, 95 % regression t-CI [+0.05, +0.65], n = 6
        '0.1':
          box:
            p: 0.050000000917624125
            p_low: 0.05
            p_high: 0.4533750088867185
            a: 0.04616469228237326
            interval: +0.05, 95 % regression t-CI [+0.05, +0.45], n = 6
          energy:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 0.7555048780869851
            a: 0.1678175664734476
            interval: +0.05, 95 % regression t-CI [+0.05, +0.76], n = 6
  reference:
    1:
      finest: finer/f0p0125
      finest_fraction: 0.012498904658715325
      parting: 0.001
      horizon: 0.010849032074111987
      orders:
        '0.001':
          box:
            p: 0.8325171742767307
            p_low: 0.632517830831031
            p_high: 1.0208771870632576
            a: 2.1943233607619485e-07
            interval: +0.83, 95 % regression t-CI [+0.63, +1.02], n = 9
          energy:
            p: 0.20091879316202169
            p_low: 0.05
            p_high: 0.48712408241575217
            a: 1.921946115376736e-07
            interval: +0.20, 95 % regression t-CI [+0.05, +0.49], n = 9
        '0.01':
          box:
            p: 0.5668307760108167
            p_low: 0.337782473151253
            p_high: 0.7742785614337069
            a: 5.02983958861994e-05
            interval: +0.57, 95 % regression t-CI [+0.34, +0.77], n = 9
          energy:
            p: 0.050000001454038656
            p_low: 0.05
            p_high: 0.6232326595372311
            a: 0.0009247968445940405
            interval: +0.05, 95 % regression t-CI [+0.05, +0.62], n = 9
        '0.1':
          box:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 0.38224359788926277
            a: 0.025970415944340665
            interval: +0.05, 95 % regression t-CI [+0.05, +0.38], n = 9
          energy:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 0.45525578609734224
            a: 0.14796846685569462
            interval: +0.05, 95 % regression t-CI [+0.05, +0.46], n = 9
    2:
      finest: finer/f0p05
      finest_fraction: 0.049976907699743466
      parting: 0.001
      horizon: 0.0011060894573843552
      orders:
        '0.001':
          box:
            p: 0.4985730182241441
            p_low: 0.07682587955356572
            p_high: 0.8546447777286934
            a: 1.8881818126777153e-07
            interval: +0.50, 95 % regression t-CI [+0.08, +0.85], n = 7
          energy:
            p: 0.05000000115685131
            p_low: 0.05
            p_high: 0.3039197862866305
            a: 1.153608703130007e-06
            interval: +0.05, 95 % regression t-CI [+0.05, +0.30], n = 7
        '0.01':
          box:
            p: 0.05000000109959869
            p_low: 0.05
            p_high: 0.49745034425325235
            a: 0.00012917329746917367
            interval: +0.05, 95 % regression t-CI [+0.05, +0.50], n = 7
          energy:
            p: 0.05000000084797799
            p_low: 0.05
            p_high: 0.4817725596730775
            a: 0.0008234508673610765
            interval: +0.05, 95 % regression t-CI [+0.05, +0.48], n = 7
        '0.1':
          box:
            p: 0.050000001194802426
            p_low: 0.05
            p_high: 0.7624470564677229
            a: 0.05714927680122899
            interval: +0.05, 95 % regression t-CI [+0.05, +0.76], n = 7
          energy:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 0.8596410347701243
            a: 0.22425293662453016
            interval: +0.05, 95 % regression t-CI [+0.05, +0.86], n = 7
  yade:
    1:
      finest: timestep/f010
      finest_fraction: 0.09995381539948693
      parting: 0.001
      horizon: 0.004148345232750677
      orders:
        '0.001':
          box:
            p: 0.9705633155015426
            p_low: 0.9394290235750425
            p_high: 1.0014410690945934
            a: 6.110159786959459e-06
            interval: +0.97, 95 % regression t-CI [+0.94, +1.00], n = 4
          energy:
            p: 1.4256573576227143
            p_low: 0.05
            p_high: 2.8210120553196556
            a: 4.212611055990687e-07
            interval: +1.43, 95 % regression t-CI [+0.05, +2.82], n = 4
        '0.01':
          box:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 2.9797306194553346
            a: 0.00043371958530894123
            interval: +0.05, 95 % regression t-CI [+0.05, +2.98], n = 4
          energy:
            p: 0.05000000088946675
            p_low: 0.05
            p_high: 1.5987936485751244
            a: 0.005255126462863944
            interval: +0.05, 95 % regression t-CI [+0.05, +1.60], n = 4
        '0.1':
          box:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 2.2169048797042463
            a: 0.07284707929902288
            interval: +0.05, 95 % regression t-CI [+0.05, +2.22], n = 4
          energy:
            p: 0.05000000116118198
            p_low: 0.05
            p_high: 3.442225965307968
            a: 0.18918342062240323
            interval: +0.05, 95 % regression t-CI [+0.05, +3.44], n = 4
variants:
- variant: default
  yardstick: false
  cpu_seconds: 17.97
  box_difference_max: 0.0
  e_diss_3periods: .nan
  e_diss_3periods_error: .nan
  engine: yade
  seed: 1
- variant: mid10
  yardstick: true
  cpu_seconds: 6.58
  box_difference_max: 0.0
  e_diss_3periods: .nan
  e_diss_3periods_error: .nan
  engine: yade
  seed: 1
