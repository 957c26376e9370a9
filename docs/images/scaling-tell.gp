set terminal pngcairo enhanced size 1000,656 font 'Sans,10'
set output 'scaling-tell.png'
set title "dpb tell (10 answers) against the round t (d = 4)" noenhanced
set datafile missing '?'
set logscale x 10
set logscale y 10
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel "t (answers so far), d = 4" noenhanced
set ylabel "CPU seconds per tell of 10 answers" noenhanced
set grid xtics ytics mytics
set key below left Left reverse maxcols 2 noenhanced
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
plot 'scaling-tell.dat' using 1:2 with linespoints lw 2 pt 7 ps 1 lc rgb '#9400d3' title "dpb, γ = 0.99", \
     'scaling-tell.dat' using 1:3 with linespoints lw 1.5 dt 4 pt 5 ps 0.9 lc rgb '#9400d3' title "NumPy reference, γ = 0.99", \
     'scaling-tell.dat' using 1:4 with linespoints lw 2 pt 7 ps 1 lc rgb '#009e73' title "dpb, no discount — t = 10⁶ not built: growing the learner takes > 30 s", \
     'scaling-tell.dat' using 1:5 with linespoints lw 1.5 dt 4 pt 5 ps 0.9 lc rgb '#009e73' title "NumPy reference, no discount"
