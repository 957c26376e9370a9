set terminal pngcairo enhanced size 1000,656 font 'Sans,10'
set output 'scaling-ask-d.png'
set title "dpb ask(10) against the dimension d (K = 20,000)" noenhanced
set datafile missing '?'
set logscale x 2
set logscale y 10
set format y '10^{%L}'
set format x '%g'
set xlabel "d (dimension), K = 20,000" noenhanced
set ylabel "CPU seconds per ask(10)" noenhanced
set grid xtics ytics mytics
set key below left Left reverse maxcols 2 noenhanced
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
plot 'scaling-ask-d.dat' using 1:2 with linespoints lw 2 pt 7 ps 1 lc rgb '#9400d3' title "dpb ask(10)", \
     'scaling-ask-d.dat' using 1:3 with linespoints lw 1.5 dt 4 pt 5 ps 0.9 lc rgb '#009e73' title "NumPy reference (fastest of 3 forms)", \
     'scaling-ask-d.dat' using 1:4 with linespoints lw 1.5 dt 2 pt 6 ps 0.8 lc rgb '#56b4e9' title "memory floor: one pass over the d×K candidates", \
     'scaling-ask-d.dat' using 1:5 with linespoints lw 1.5 dt 2 pt 6 ps 0.8 lc rgb '#e69f00' title "arithmetic floor: K·d(d+5)/2 multiply–adds at the measured rate"
