set terminal pngcairo enhanced size 1000,710 font 'Sans,10'
set output 'scaling-baselines-M.png'
set title "The baselines' ask(10) against M (K = 20,000, 100 answers)" noenhanced
set datafile missing '?'
set logscale x 10
set logscale y 10
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel "M (posterior samples), K = 20,000, d = 4" noenhanced
set ylabel "CPU seconds per ask(10)" noenhanced
set grid xtics ytics mytics
set key below left Left reverse maxcols 2 noenhanced
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
plot 'scaling-baselines-M.dat' using 1:2 with linespoints lw 2 pt 7 ps 1 lc rgb '#9400d3' title "Greedy (volume removal)", \
     'scaling-baselines-M.dat' using 1:3 with linespoints lw 2 pt 7 ps 1 lc rgb '#009e73' title "Medoid (volume removal)", \
     'scaling-baselines-M.dat' using 1:4 with linespoints lw 2 pt 7 ps 1 lc rgb '#56b4e9' title "DPP (volume removal)", \
     'scaling-baselines-M.dat' using 1:5 with linespoints lw 2 pt 7 ps 1 lc rgb '#e69f00' title "Information (mutual information)", \
     'scaling-baselines-M.dat' using 1:6 with linespoints lw 2 pt 7 ps 1 lc rgb '#d55e00' title "Max Regret (max regret)", \
     'scaling-baselines-M.dat' using 1:7 with linespoints lw 2 pt 7 ps 1 lc rgb '#0072b2' title "Random (random)", \
     'scaling-baselines-M.dat' using 1:8 with linespoints lw 1.5 dt 2 pt 6 ps 0.8 lc rgb '#9400d3' title "floor: K·M packet exp (volume removal)", \
     'scaling-baselines-M.dat' using 1:9 with linespoints lw 1.5 dt 2 pt 6 ps 0.8 lc rgb '#e69f00' title "floor: K·M packet exp + division (mutual information)", \
     'scaling-baselines-M.dat' using 1:10 with linespoints lw 1.5 dt 2 pt 6 ps 0.8 lc rgb '#d55e00' title "floor: 2K·M·d multiply–adds (max regret)"
